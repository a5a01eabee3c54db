/* cpp_demo_type.h: struct cpp_demo_type, what ubx/cppdemo writes on its `demo` port (microblx's cppdemo type). */
#ifndef UBX_CPP_DEMO_TYPE_H
#define UBX_CPP_DEMO_TYPE_H

#include <stdint.h>

/* id: the block's name (cut to 15 characters); data: the last 256 inputs,
 * data[k % 256] the k-th (from 0 at start). */
struct cpp_demo_type {
	char id[16];
	uint32_t data[256];
};

#endif
