/* robot_config.c: the config checks the robot blocks share (ubx/robot_sim, ubx/kinematics, ubx/cart_trajgen). */
#include "robot_config.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#include "../common/blkcfg.h"

int robot_num_joints(const ubx_block_t *b, size_t *n)
{
	int ret = blkcfg_count(b, "num_joints", 0, n);

	if (!ret && *n > ROBOT_MAX_JOINTS) {
		ubx_err(b, "config 'num_joints': %zu, expected 1..%d", *n, ROBOT_MAX_JOINTS);
		ret = UBX_ECONFIG_VALUE;
	}
	return ret;
}

int robot_on_config(ubx_block_t *b, const char *name)
{
	size_t n;

	return strcmp(name, "num_joints") == 0 ? robot_num_joints(b, &n) : UBX_OK;
}

int robot_timeout_steps(const ubx_block_t *b, double dt, unsigned long *steps)
{
	const int *v;
	int timeout_ms = ubx_config_get_int(b, "timeout_ms", &v) > 0 ? *v : 100;
	double hold;

	if (timeout_ms < 0) {
		ubx_err(b, "config timeout_ms: %d, expected >= 0", timeout_ms);
		return UBX_ECONFIG_VALUE;
	}
	/* whole steps (a little slack for rounding: 100 ms at dt 0.001 are
	 * 100 steps) */
	hold = floor(timeout_ms * 1e-3 / dt + 1e-9);
	*steps = hold < (double)(ULONG_MAX / 2) ? (unsigned long)hold : ULONG_MAX / 2;
	return UBX_OK;
}
