/* thres_event.h: struct thres_event, what ubx/threshold writes on its `event` port when its input passes the threshold. */
#ifndef UBX_THRES_EVENT_H
#define UBX_THRES_EVENT_H

#include <ubx/ubx.h>

/* dir: 1 rising (the input went above the threshold), 0 falling (back to
 * or below it); ts: when the step that saw it read the input
 * (ubx_gettime). microblx's layout, so its readers of the event work. */
struct thres_event {
	int dir;
	struct ubx_timespec ts;
};

#endif
