/* fuzz_can_pdo.c: libFuzzer harness of the robot_can wire protocol: any
 * frame (id, flags, dlc, data as received) decodes without a crash, and a
 * node's TPDO made by can_pdo_feedback decodes to its values. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "can_pdo.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct can_frame f;
	struct can_pdo_msg m;
	enum can_pdo_kind kind;
	int32_t pos, vel;
	int node;

	memset(&f, 0, sizeof(f));
	memcpy(&f, data, size < sizeof(f) ? size : sizeof(f));
	memset(&m, 0, sizeof(m));
	kind = can_pdo_decode(&f, &m);
	/* a node's frame names a node; an error frame (CAN_PDO_BUS) is the
	 * local controller's and names none */
	if (kind != CAN_PDO_OTHER && kind != CAN_PDO_BUS && (m.node < CAN_PDO_NODE_MIN || m.node > CAN_PDO_NODE_MAX))
		abort();
	if (kind == CAN_PDO_BUS && (m.bus < CAN_PDO_BUS_NOTE || m.bus > CAN_PDO_BUS_OFF))
		abort();
	if (size < 9)
		return 0;
	node = CAN_PDO_NODE_MIN + data[0] % CAN_PDO_NODE_MAX;
	memcpy(&pos, data + 1, 4);
	memcpy(&vel, data + 5, 4);
	can_pdo_feedback(&f, node, pos, vel);
	if (can_pdo_decode(&f, &m) != CAN_PDO_FEEDBACK || m.node != node || m.pos != pos || m.vel != vel)
		abort();
	return 0;
}
