/* test_can_pdo.c: the robot_can frames byte by byte, their classification, and the scaling's rounding and saturation, the velocity limit. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can_pdo.h"

static int failures;

#define CHECK(cond) \
	do { \
		if (!(cond)) { \
			fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
			failures++; \
		} \
	} while (0)

static int bytes_are(const struct can_frame *f, const uint8_t *want, int len)
{
	return f->len == len && memcmp(f->data, want, (size_t)len) == 0;
}

/* COB-IDs and little-endian payloads as docs/robot-can.md writes them. */
static void test_encode(void)
{
	static const uint8_t nmt_start[] = { 0x01, 0x05 }, nmt_stop_all[] = { 0x02, 0x00 };
	static const uint8_t cmd[] = { 0x78, 0x56, 0x34, 0x12 }, cmd_neg[] = { 0xff, 0xff, 0xff, 0xff };
	static const uint8_t fb[] = { 0xe8, 0x03, 0x00, 0x00, 0x18, 0xfc, 0xff, 0xff };
	struct can_frame f;

	can_pdo_nmt(&f, CAN_PDO_NMT_START, 5);
	CHECK(f.can_id == 0x000 && bytes_are(&f, nmt_start, 2));
	can_pdo_nmt(&f, CAN_PDO_NMT_STOP, 0);
	CHECK(f.can_id == 0x000 && bytes_are(&f, nmt_stop_all, 2));
	can_pdo_command(&f, 3, 0x12345678);
	CHECK(f.can_id == 0x203 && bytes_are(&f, cmd, 4));
	can_pdo_command(&f, 127, -1);
	CHECK(f.can_id == 0x27f && bytes_are(&f, cmd_neg, 4));
	can_pdo_feedback(&f, 1, 1000, -1000);
	CHECK(f.can_id == 0x181 && bytes_are(&f, fb, 8));
}

static void test_decode(void)
{
	struct can_frame f;
	struct can_pdo_msg m;

	can_pdo_feedback(&f, 42, INT32_MIN, INT32_MAX);
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_FEEDBACK);
	CHECK(m.node == 42 && m.pos == INT32_MIN && m.vel == INT32_MAX);
	f.len = 6;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_MALFORMED && m.node == 42);

	memset(&f, 0, sizeof(f));
	f.can_id = 0x087;
	f.len = 8;
	f.data[0] = 0x10; /* 0x1000: generic error */
	f.data[1] = 0x10;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_EMERGENCY && m.node == 7 && m.emcy == 0x1010);
	f.data[0] = f.data[1] = 0;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_EMERGENCY && m.emcy == 0);
	/* too short for its code: an error, never the "error reset" code 0 */
	f.len = 0;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_EMERGENCY && m.emcy == CAN_PDO_EMCY_NO_CODE);
	f.len = 1;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_EMERGENCY && m.emcy == CAN_PDO_EMCY_NO_CODE);
	f.len = 8;

	/* not ours: SYNC (0x080, node 0), our own RPDO, NMT, flags */
	f.can_id = 0x080;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_OTHER);
	can_pdo_command(&f, 2, 7);
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_OTHER);
	can_pdo_nmt(&f, CAN_PDO_NMT_START, 2);
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_OTHER);
	can_pdo_feedback(&f, 2, 1, 1);
	f.can_id |= CAN_RTR_FLAG;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_OTHER);
	can_pdo_feedback(&f, 2, 1, 1);
	f.can_id |= CAN_EFF_FLAG;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_OTHER);
	/* an error frame is never feedback, whatever its id bits */
	can_pdo_feedback(&f, 1, 1, 1);
	f.can_id |= CAN_ERR_FLAG;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_BUS);
}

/* Error frames of the local controller as the kernel writes them
 * (linux/can/error.h; can_change_state, can_restart): the state they say. */
static void test_error_frames(void)
{
	static const struct {
		canid_t cls;
		uint8_t ctrl;
		enum can_pdo_bus bus;
	} cases[] = {
		{ CAN_ERR_BUSOFF, 0, CAN_PDO_BUS_OFF },
		{ CAN_ERR_BUSOFF | CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, CAN_PDO_BUS_OFF },
		{ CAN_ERR_BUSOFF | CAN_ERR_RESTARTED, 0, CAN_PDO_BUS_OFF },
		{ CAN_ERR_RESTARTED, 0, CAN_PDO_BUS_ACTIVE },
		{ CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE, CAN_PDO_BUS_PASSIVE },
		{ CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_WARNING, CAN_PDO_BUS_PASSIVE },
		{ CAN_ERR_CRTL, CAN_ERR_CRTL_TX_WARNING, CAN_PDO_BUS_ACTIVE },
		{ CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE, CAN_PDO_BUS_ACTIVE },
		{ CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW, CAN_PDO_BUS_NOTE },
		{ CAN_ERR_CRTL, CAN_ERR_CRTL_UNSPEC, CAN_PDO_BUS_NOTE },
		{ CAN_ERR_PROT | CAN_ERR_BUSERROR, 0, CAN_PDO_BUS_NOTE },
		{ CAN_ERR_ACK, 0, CAN_PDO_BUS_NOTE },
	};
	struct can_frame f;
	struct can_pdo_msg m;

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		memset(&f, 0, sizeof(f));
		f.can_id = CAN_ERR_FLAG | cases[i].cls;
		f.len = CAN_ERR_DLC;
		f.data[1] = cases[i].ctrl;
		if (can_pdo_decode(&f, &m) != CAN_PDO_BUS || m.bus != cases[i].bus) {
			fprintf(stderr, "%s:%d: error frame %zu (class 0x%x, ctrl 0x%x): bus %d, expected %d\n",
				__FILE__, __LINE__, i, (unsigned)cases[i].cls, cases[i].ctrl, (int)m.bus,
				(int)cases[i].bus);
			failures++;
		}
	}
	/* the driver subscribes to exactly the classes that change the state */
	CHECK(CAN_PDO_ERR_MASK == (CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED));
	/* a short error frame carries no controller byte */
	memset(&f, 0, sizeof(f));
	f.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
	f.len = 1;
	f.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
	CHECK(can_pdo_decode(&f, &m) == CAN_PDO_BUS && m.bus == CAN_PDO_BUS_NOTE);
}

static void test_scaling(void)
{
	CHECK(can_pdo_to_counts(0.5, 1000) == 500);
	CHECK(can_pdo_to_counts(-1.2346, 1000) == -1235);
	CHECK(can_pdo_to_counts(2.5, 1) == 2); /* halfway: to even (nearbyint's default mode) */
	CHECK(can_pdo_to_counts(3.5, 1) == 4);
	CHECK(can_pdo_to_counts(0.0004, 1000) == 0);
	CHECK(can_pdo_to_counts(0.0006, 1000) == 1);
	CHECK(can_pdo_to_counts(-0.0006, 1000) == -1);
	CHECK(can_pdo_to_counts(1e12, 1000) == INT32_MAX);
	CHECK(can_pdo_to_counts(-1e12, 1000) == INT32_MIN);
	CHECK(can_pdo_to_counts(INFINITY, 1) == INT32_MAX);
	CHECK(can_pdo_to_counts(NAN, 1000) == 0);
	CHECK(can_pdo_to_counts(1.0, -4096) == -4096); /* a negative scale flips the direction */
	CHECK(can_pdo_from_counts(500, 1000) == 0.5);
	CHECK(can_pdo_from_counts(-4096, -4096) == 1.0);
	/* unwrapping the int32 position: steps across the wrap either way,
	 * far beyond the int32 range, and ordinary steps */
	CHECK(can_pdo_unwrap(0, 1000) == 1000);
	CHECK(can_pdo_unwrap(1000, -1000) == -1000);
	CHECK(can_pdo_unwrap(INT32_MAX, INT32_MIN) == (int64_t)INT32_MAX + 1);
	CHECK(can_pdo_unwrap(INT32_MIN, INT32_MAX) == (int64_t)INT32_MIN - 1);
	CHECK(can_pdo_unwrap((int64_t)INT32_MAX + 1000, INT32_MIN + 2000) == (int64_t)INT32_MAX + 2001);
	CHECK(can_pdo_unwrap(5LL << 32, 7) == (5LL << 32) + 7);
	CHECK(can_pdo_unwrap(-(5LL << 32) - 3, -1) == -(5LL << 32) - 1);
	{
		int64_t p = 0;
		int32_t raw = 0;

		for (int k = 0; k < 10000; k++) { /* 10000 steps of 1e6 counts: 2.3 wraps */
			raw = (int32_t)((uint32_t)raw + 1000000u);
			p = can_pdo_unwrap(p, raw);
		}
		CHECK(p == 10000LL * 1000000);
	}
	CHECK(can_pdo_from_counts((int64_t)1 << 40, 1024) == (double)((int64_t)1 << 30));
	/* round trip within half a count */
	for (int k = -1000; k <= 1000; k++) {
		double rad = k * 0.00123;
		double back = can_pdo_from_counts(can_pdo_to_counts(rad, 651.9), 651.9);

		CHECK(fabs(back - rad) <= 0.5 / 651.9 + 1e-15);
	}
}

/* The velocity limit: within it unchanged, beyond it the limit with the
 * command's sign, INFINITY (no limit) never limits. */
static void test_limit(void)
{
	CHECK(can_pdo_limit(0.5, 1.0) == 0.5);
	CHECK(can_pdo_limit(-0.5, 1.0) == -0.5);
	CHECK(can_pdo_limit(1.0, 1.0) == 1.0); /* at the limit: not beyond it */
	CHECK(can_pdo_limit(-1.0, 1.0) == -1.0);
	CHECK(can_pdo_limit(1.5, 1.0) == 1.0);
	CHECK(can_pdo_limit(-1e12, 0.75) == -0.75);
	CHECK(can_pdo_limit(1e300, INFINITY) == 1e300);
	CHECK(can_pdo_limit(-1e300, INFINITY) == -1e300);
	CHECK(isnan(can_pdo_limit(NAN, 1.0)));
	/* limited, then scaled: 2 rad/s beyond 0.75 are 750 counts at 1000 */
	CHECK(can_pdo_to_counts(can_pdo_limit(2.0, 0.75), 1000) == 750);
	CHECK(can_pdo_to_counts(can_pdo_limit(-1e12, 0.75), -4096) == 3072);
}

int main(void)
{
	test_encode();
	test_limit();
	test_decode();
	test_error_frames();
	test_scaling();
	if (failures) {
		fprintf(stderr, "%d checks failed\n", failures);
		return 1;
	}
	return 0;
}
