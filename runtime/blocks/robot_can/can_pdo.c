/* can_pdo.c: encoding and decoding of the robot_can frames, and the joint scaling. */
#include "can_pdo.h"

#include <math.h>
#include <string.h>

/* Little-endian on the wire whatever the host's order (CANopen's rule). */
static void put_le32(uint8_t *p, int32_t v)
{
	uint32_t u = (uint32_t)v;

	p[0] = (uint8_t)u;
	p[1] = (uint8_t)(u >> 8);
	p[2] = (uint8_t)(u >> 16);
	p[3] = (uint8_t)(u >> 24);
}

static int32_t get_le32(const uint8_t *p)
{
	uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;

	return (int32_t)u; /* two's complement: gcc and clang define the conversion */
}

void can_pdo_nmt(struct can_frame *f, enum can_pdo_nmt cs, int node)
{
	memset(f, 0, sizeof(*f));
	f->can_id = CAN_PDO_NMT_ID;
	f->len = 2;
	f->data[0] = (uint8_t)cs;
	f->data[1] = (uint8_t)node;
}

void can_pdo_command(struct can_frame *f, int node, int32_t vel)
{
	memset(f, 0, sizeof(*f));
	f->can_id = (canid_t)(CAN_PDO_RPDO1_BASE + node);
	f->len = CAN_PDO_RPDO_DLC;
	put_le32(f->data, vel);
}

void can_pdo_feedback(struct can_frame *f, int node, int32_t pos, int32_t vel)
{
	memset(f, 0, sizeof(*f));
	f->can_id = (canid_t)(CAN_PDO_TPDO1_BASE + node);
	f->len = CAN_PDO_TPDO_DLC;
	put_le32(f->data, pos);
	put_le32(f->data + 4, vel);
}

/* An error frame's meaning for the driver (can_pdo_decode's comment). */
static enum can_pdo_kind can_pdo_error_frame(const struct can_frame *f, struct can_pdo_msg *m)
{
	canid_t id = f->can_id;
	uint8_t ctrl = f->len >= 2 ? f->data[1] : 0;

	memset(m, 0, sizeof(*m));
	if (id & CAN_ERR_BUSOFF) {
		m->bus = CAN_PDO_BUS_OFF;
	} else if (id & CAN_ERR_RESTARTED) {
		m->bus = CAN_PDO_BUS_ACTIVE;
	} else if (id & CAN_ERR_CRTL) {
		m->ctrl = ctrl;
		if (ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE))
			m->bus = CAN_PDO_BUS_PASSIVE;
		else if (ctrl & (CAN_ERR_CRTL_ACTIVE | CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING))
			m->bus = CAN_PDO_BUS_ACTIVE;
	}
	return CAN_PDO_BUS;
}

enum can_pdo_kind can_pdo_decode(const struct can_frame *f, struct can_pdo_msg *m)
{
	canid_t id = f->can_id;
	int fn, node;

	if (id & CAN_ERR_FLAG)
		return can_pdo_error_frame(f, m);
	if (id & (CAN_EFF_FLAG | CAN_RTR_FLAG))
		return CAN_PDO_OTHER;
	fn = (int)(id & 0x780); /* the function code: the top 4 of the 11 bits */
	node = (int)(id & 0x7f);
	if (node < CAN_PDO_NODE_MIN || (fn != CAN_PDO_TPDO1_BASE && fn != CAN_PDO_EMCY_BASE))
		return CAN_PDO_OTHER;
	memset(m, 0, sizeof(*m));
	m->node = node;
	if (fn == CAN_PDO_EMCY_BASE) {
		m->emcy = f->len >= 2 ? (uint16_t)(f->data[0] | f->data[1] << 8) : CAN_PDO_EMCY_NO_CODE;
		return CAN_PDO_EMERGENCY;
	}
	if (f->len != CAN_PDO_TPDO_DLC)
		return CAN_PDO_MALFORMED;
	m->pos = get_le32(f->data);
	m->vel = get_le32(f->data + 4);
	return CAN_PDO_FEEDBACK;
}

int32_t can_pdo_to_counts(double value, double scale)
{
	double c = nearbyint(value * scale);

	if (isnan(c))
		return 0;
	if (c >= (double)INT32_MAX)
		return INT32_MAX;
	if (c <= (double)INT32_MIN)
		return INT32_MIN;
	return (int32_t)c;
}

double can_pdo_limit(double value, double max)
{
	if (value > max)
		return max;
	if (value < -max)
		return -max;
	return value;
}

double can_pdo_from_counts(int64_t counts, double scale)
{
	return (double)counts / scale;
}

int64_t can_pdo_unwrap(int64_t prev, int32_t raw)
{
	/* the step modulo 2^32, as a signed value (unsigned arithmetic wraps
	 * by definition; the conversion back is two's complement in gcc and
	 * clang) */
	int32_t step = (int32_t)((uint32_t)raw - (uint32_t)prev);

	return prev + step;
}
