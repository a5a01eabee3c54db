/* robot_config.h: the config checks the robot blocks share (ubx/robot_sim, ubx/kinematics, ubx/cart_trajgen). */
#ifndef UBX_ROBOT_CONFIG_H
#define UBX_ROBOT_CONFIG_H

#include <stddef.h>

#include <ubx/block.h>

enum { ROBOT_MAX_JOINTS = 16 };

/* The declared checks of the configs the robot blocks share (what
 * robot_num_joints and robot_timeout_steps check), for their config
 * entries. */
#define ROBOT_NUM_JOINTS_CHECKS .checks = UBX_CHECKS(UBX_RANGE(1, ROBOT_MAX_JOINTS))
#define ROBOT_TIMEOUT_MS_CHECKS .def = "100", .checks = UBX_CHECKS(UBX_AT_LEAST(0))

/* The config num_joints (long, 1..16) into *n. Fails (logged, naming the
 * config) with UBX_ECONFIG_VALUE outside 1..16 or unset, or the error of
 * ubx_config_get_long. */
int robot_num_joints(const ubx_block_t *b, size_t *n);

/* An on_config hook checking num_joints when it is set, so that
 * `ubx-launch -validate` reports a bad count before anything runs. Fails
 * as robot_num_joints; other configs always pass. */
int robot_on_config(ubx_block_t *b, const char *name);

/* The config timeout_ms (int, default 100, >= 0) as whole steps of dt
 * seconds (simulated time: an input is held for that many steps after its
 * arrival), into *steps; a dt so small that the count passes 2^63 gives
 * that cap (held for good; converting it would be undefined). Fails
 * (logged, naming the config) with UBX_ECONFIG_VALUE for a negative value. */
int robot_timeout_steps(const ubx_block_t *b, double dt, unsigned long *steps);

#endif
