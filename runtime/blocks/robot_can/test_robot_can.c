/* test_robot_can.c: ubx/robot_can's shape and its config and interface errors (each names the block's config; init leaves the block preinit).
 *
 * Runs on the host, whose kernel may have no SocketCAN, and in the qemu
 * guest (test_qemu.sh), which has: the interface checks expect the message
 * of whichever kernel this is. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>

#include "../common/blocktest.h"

static const char *const modules[] = { "robot_can", NULL };

/* Whether this kernel has CAN_RAW sockets. */
static int have_socketcan(void)
{
	int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);

	if (fd < 0)
		return 0;
	close(fd);
	return 1;
}

static ubx_block_t *rcan(ubx_node_t *nd, const char *name, const char *ifname, long num_joints)
{
	ubx_block_t *b = bt_block(nd, "ubx/robot_can", name);

	if (ifname)
		bt_set_str(b, "interface", ifname);
	if (num_joints)
		bt_set_int(b, "num_joints", num_joints);
	return b;
}

/* Init must fail with `code`, log `needle`, leave the block preinit and
 * leave the node's error detail (what ubx-launch prints) naming the block
 * and containing `needle`. */
static void expect_init_error(ubx_block_t *b, int code, const char *needle)
{
	int ret = ubx_block_init(b);
	const char *detail = ubx_node_last_error(b->node);

	if (ret != code)
		bt_fail(__FILE__, __LINE__, "%s: init gave %d (%s), expected %d (%s)", b->name, ret,
			ubx_strerror(ret), code, ubx_strerror(code));
	if (!bt_log_contains(b->node, needle))
		bt_fail(__FILE__, __LINE__, "%s: no log message containing \"%s\"", b->name, needle);
	if (strncmp(detail, b->name, strlen(b->name)) != 0 || !strstr(detail, needle))
		bt_fail(__FILE__, __LINE__, "%s: error detail \"%s\" does not name the block and \"%s\"",
			b->name, detail, needle);
	BT_CHECK(b->state == UBX_STATE_PREINIT);
}

static void test_shape(ubx_node_t *nd)
{
	ubx_block_t *b = rcan(nd, "shape", "can0", 6);
	static const char *const ports[] = { "msr_jntpos", "msr_jntvel", "cmd_jntvel", "status" };

	for (size_t i = 0; i < 4; i++) {
		ubx_port_t *p = ubx_port_get(b, ports[i]);

		BT_CHECK(p);
		BT_CHECK((i == 2 ? p->in_len : p->out_len) == 6);
	}
	BT_CHECK(strcmp(ubx_port_get(b, "status")->out_type->name, "int") == 0);
}

/* A double config set to `len` values of v on a block of `joints` joints:
 * init must fail with code and needle. */
struct dcase {
	const char *block, *config;
	long joints;
	double v[2];
	size_t len;
	int code;
	const char *needle;
};

static const struct dcase dcases[] = {
	{ "scale_len", "pos_scale", 3, { 1000, 2000 }, 2, UBX_ECONFIG_LEN,
		"config 'pos_scale': 2 values, expected 1 or num_joints (3)" },
	{ "scale0", "vel_scale", 2, { 0 }, 1, UBX_ECONFIG_VALUE,
		"config 'vel_scale': 0, expected a number other than 0" },
	{ "vmax_len", "max_jntvel", 3, { 1, 2 }, 2, UBX_ECONFIG_LEN,
		"config 'max_jntvel': 2 values, expected 1 or num_joints (3)" },
	{ "vmax0", "max_jntvel", 2, { 0 }, 1, UBX_ECONFIG_VALUE,
		"config 'max_jntvel': 0, expected > 0" },
	{ "vmax_neg", "max_jntvel", 2, { 1, -2 }, 2, UBX_ECONFIG_VALUE,
		"config 'max_jntvel': at [2]: -2, expected > 0" },
	{ "vmax_inf", "max_jntvel", 2, { INFINITY }, 1, UBX_ECONFIG_VALUE,
		"config 'max_jntvel': Infinity, expected > 0" },
	{ "vmax_nan", "max_jntvel", 2, { 1, NAN }, 2, UBX_ECONFIG_VALUE,
		"config 'max_jntvel': at [2]: NaN, expected > 0" },
};

static void test_config_errors(ubx_node_t *nd)
{
	ubx_block_t *b;
	int ids[3] = { 1, 2, 2 };

	expect_init_error(rcan(nd, "no_if", NULL, 2), UBX_ECONFIG_UNSET, "interface");
	expect_init_error(rcan(nd, "no_n", "can0", 0), UBX_ECONFIG_UNSET, "num_joints");
	expect_init_error(rcan(nd, "n17", "can0", 17), UBX_ECONFIG_VALUE,
		"config 'num_joints': 17, expected 1..16");
	b = rcan(nd, "n0", "can0", 0);
	BT_ERR(ubx_config_set(b, "num_joints", &(int){ 0 }, 1), UBX_ECONFIG_VALUE); /* a port length of 0: the core refuses */
	expect_init_error(rcan(nd, "longif", "can_interface_name_too_long", 1), UBX_EOVERFLOW,
		"config interface: longer than 15 characters");

	b = rcan(nd, "dup", "can0", 3);
	BT_OK(ubx_config_set(b, "node_ids", ids, 3));
	expect_init_error(b, UBX_ECONFIG_VALUE, "config 'node_ids': at [3]: 2, expected no value twice (also at [2])");
	b = rcan(nd, "ids_len", "can0", 3);
	BT_OK(ubx_config_set(b, "node_ids", ids, 2));
	expect_init_error(b, UBX_ECONFIG_LEN, "config 'node_ids': 2 values, expected num_joints (3)");
	b = rcan(nd, "id128", "can0", 1);
	ids[0] = 128;
	BT_OK(ubx_config_set(b, "node_ids", ids, 1));
	expect_init_error(b, UBX_ECONFIG_VALUE, "config 'node_ids': 128, expected 1..127");

	/* the per-joint double configs: the length rule, the scales non-zero,
	 * max_jntvel finite and > 0 (unset: no limit) */
	for (size_t k = 0; k < sizeof(dcases) / sizeof(dcases[0]); k++) {
		const struct dcase *c = &dcases[k];

		b = rcan(nd, c->block, "can0", c->joints);
		bt_set_doubles(b, c->config, c->v, c->len);
		expect_init_error(b, c->code, c->needle);
	}
	b = rcan(nd, "timeout0", "can0", 2);
	bt_set_int(b, "timeout_ms", 0);
	expect_init_error(b, UBX_ECONFIG_VALUE, "config 'timeout_ms': 0, expected 1..3600000");
}

/* A missing interface, and one that is not CAN ("lo"). */
static void test_interface_errors(ubx_node_t *nd)
{
	if (!have_socketcan()) {
		expect_init_error(rcan(nd, "nocan", "can7", 2), UBX_ESYSTEM,
			"config interface: can7: no SocketCAN in this kernel");
		return;
	}
	expect_init_error(rcan(nd, "missing", "can7", 2), UBX_ECONFIG_VALUE,
		"config interface: no network interface 'can7'");
	expect_init_error(rcan(nd, "notcan", "lo", 2), UBX_ECONFIG_VALUE,
		"config interface: 'lo' is not a CAN interface");
	if (access("/sys/class/net/vcan_down", F_OK) == 0) /* made by test_qemu.sh, never set up */
		expect_init_error(rcan(nd, "down", "vcan_down", 2), UBX_ECONFIG_VALUE,
			"config interface: 'vcan_down' is down (ip link set up vcan_down)");
}

int main(void)
{
	ubx_node_t *nd = bt_node(modules);

	test_shape(nd);
	test_config_errors(nd);
	test_interface_errors(nd);
	ubx_node_destroy(nd);
	printf("test_robot_can: ok (%s)\n", have_socketcan() ? "with SocketCAN" : "kernel without SocketCAN");
	return 0;
}
