/* can_pdo.h: the robot_can wire protocol (docs/robot-can.md): CANopen-style NMT, RPDO, TPDO and EMCY frames, and the joint scaling. */
#ifndef UBX_CAN_PDO_H
#define UBX_CAN_PDO_H

#include <stdint.h>

#include <linux/can.h>
#include <linux/can/error.h>

/* COB-IDs (11-bit identifiers) as CANopen's predefined connection set
 * has them: function code + node id. */
enum {
	CAN_PDO_NMT_ID = 0x000,
	CAN_PDO_EMCY_BASE = 0x080,  /* emergency, node -> driver */
	CAN_PDO_TPDO1_BASE = 0x180, /* feedback, node -> driver */
	CAN_PDO_RPDO1_BASE = 0x200, /* command, driver -> node */
	CAN_PDO_NODE_MIN = 1,
	CAN_PDO_NODE_MAX = 127,
	CAN_PDO_TPDO_DLC = 8, /* int32 position, int32 velocity */
	CAN_PDO_RPDO_DLC = 4, /* int32 velocity */
	/* an EMCY too short to carry its error code: counted as an error
	 * (CANopen's device-specific range), never as "error reset" */
	CAN_PDO_EMCY_NO_CODE = 0xffff,
};

/* The error classes the driver subscribes to (CAN_RAW_ERR_FILTER): the
 * controller's state changes (error passive, bus-off, back to active) and
 * its restart. Protocol, ack and transceiver errors come in the thousands
 * on a bad bus and end as one of these states when they matter. */
#define CAN_PDO_ERR_MASK (CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED)

/* NMT command specifiers (first byte of an NMT frame). */
enum can_pdo_nmt {
	CAN_PDO_NMT_START = 0x01,
	CAN_PDO_NMT_STOP = 0x02,
};

/* What a received frame is, for the driver. */
enum can_pdo_kind {
	CAN_PDO_OTHER = 0, /* not ours: another id, RTR, extended or error frame */
	CAN_PDO_FEEDBACK,  /* a well-formed TPDO */
	CAN_PDO_MALFORMED, /* a TPDO of the wrong length */
	CAN_PDO_EMERGENCY, /* an EMCY frame; error code 0 means "error reset" */
	CAN_PDO_BUS,       /* an error frame of the local controller (can_pdo_msg.bus) */
};

/* What an error frame says about the local CAN controller. */
enum can_pdo_bus {
	CAN_PDO_BUS_NOTE = 0, /* no state change (e.g. a buffer overflow: frames lost) */
	CAN_PDO_BUS_ACTIVE,   /* error active or warning again, or restarted: the bus works */
	CAN_PDO_BUS_PASSIVE,  /* error passive (RX or TX): the bus is failing */
	CAN_PDO_BUS_OFF,      /* bus-off: the controller takes no part in the bus */
};

/* A decoded frame from a node. */
struct can_pdo_msg {
	int node;             /* 1..127, valid for FEEDBACK, MALFORMED and EMERGENCY */
	int32_t pos;          /* CAN_PDO_FEEDBACK: position counts */
	int32_t vel;          /* CAN_PDO_FEEDBACK: velocity counts */
	uint16_t emcy;        /* CAN_PDO_EMERGENCY: the error code (CAN_PDO_EMCY_NO_CODE without one) */
	enum can_pdo_bus bus; /* CAN_PDO_BUS: the controller's state */
	uint8_t ctrl;         /* CAN_PDO_BUS: data[1] of a controller-problem frame (CAN_ERR_CRTL_*) */
};

/* Fills f with the NMT command cs for node (0: all nodes). Cannot fail. */
void can_pdo_nmt(struct can_frame *f, enum can_pdo_nmt cs, int node);

/* Fills f with the RPDO carrying vel counts to node. Cannot fail. */
void can_pdo_command(struct can_frame *f, int node, int32_t vel);

/* Fills f with the TPDO of node (what a motor controller sends). Cannot fail. */
void can_pdo_feedback(struct can_frame *f, int node, int32_t pos, int32_t vel);

/* Classifies f and decodes it into m. Never fails: anything that is not a
 * frame of this protocol or an error frame is CAN_PDO_OTHER. An error
 * frame (CAN_ERR_FLAG) is CAN_PDO_BUS with m->bus: bus-off wins over a
 * restart, a restart over a controller state; a controller-problem frame
 * (CAN_ERR_CRTL) is passive when data[1] says RX or TX passive, active
 * when it says warning or active, else a note; any other error is a note. */
enum can_pdo_kind can_pdo_decode(const struct can_frame *f, struct can_pdo_msg *m);

/* value * scale rounded to the nearest count, saturated to the int32 range;
 * NaN gives 0. */
int32_t can_pdo_to_counts(double value, double scale);

/* value limited to -max..max (max > 0; INFINITY: no limit), the velocity
 * limit applied before can_pdo_to_counts. NaN is returned as it is (the
 * driver never commands one). Cannot fail. */
double can_pdo_limit(double value, double max);

/* counts / scale. */
double can_pdo_from_counts(int64_t counts, double scale);

/* The position counts after `prev` (a running 64-bit count) given the next
 * raw int32 value from the node: prev plus the raw step taken modulo 2^32,
 * so that a position keeps going where the node's int32 wraps (a
 * continuous joint). Steps of 2^31 counts or more between two frames are
 * taken the short way. Cannot fail. */
int64_t can_pdo_unwrap(int64_t prev, int32_t raw);

#endif
