/* robot_config.c: the config checks the joint-space robot blocks share (ubx/robot_sim, ubx/kinematics). */
#include "robot_config.h"

#include <string.h>

#include "../common/blkcfg.h"

int robot_num_joints(const ubx_block_t *b, size_t *n)
{
	int ret = blkcfg_count(b, "num_joints", 0, n);

	if (!ret && *n > ROBOT_MAX_JOINTS) {
		ubx_err(b, "config num_joints: %zu, expected 1..%d", *n, ROBOT_MAX_JOINTS);
		ret = UBX_ECONFIG_VALUE;
	}
	return ret;
}

int robot_on_config(ubx_block_t *b, const char *name)
{
	size_t n;

	return strcmp(name, "num_joints") == 0 ? robot_num_joints(b, &n) : UBX_OK;
}
