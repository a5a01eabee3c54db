/* chain.h: a serial kinematic chain (base link to tip link of a URDF tree): forward kinematics, Jacobian, damped least-squares inverse.
 *
 * The chain is fixed-size (at most CHAIN_MAX_JOINTS movable joints, fixed
 * joints folded into the movable ones' origins), so that evaluating it
 * allocates nothing: chain_fk, chain_jacobian and chain_dls are step-path
 * safe. Frames and units: docs/robot.md (twists [vx vy vz wx wy wz] of the
 * tip's origin, in the base frame). */
#ifndef UBX_ROBOT_CHAIN_H
#define UBX_ROBOT_CHAIN_H

#include <stddef.h>

#include "frame.h"
#include "urdf.h"

enum { CHAIN_MAX_JOINTS = 16 };

struct chain {
	size_t n;                           /* movable joints */
	struct frame pre[CHAIN_MAX_JOINTS]; /* joint i's frame in the moving frame of joint i-1 (or the base) */
	double axis[CHAIN_MAX_JOINTS][3];   /* unit axis in joint i's frame */
	int prismatic[CHAIN_MAX_JOINTS];
	struct frame tip; /* the tip link in the moving frame of the last joint */
};

/* The state of the chain at one joint position: tip pose, and per joint
 * its axis and origin in the base frame (what the Jacobian needs). */
struct chain_state {
	struct frame tip;
	double z[CHAIN_MAX_JOINTS][3];
	double o[CHAIN_MAX_JOINTS][3];
};

/* The chain of model m from link `base` to link `tip` (NULL or "": the
 * model's single root link, and the single leaf below base). Returns 0, or
 * UBX_ECONFIG_VALUE with a one-line reason in err (size bytes), naming the
 * file: an unknown link, several roots or leaves to choose from, a tip not
 * below base, more than CHAIN_MAX_JOINTS movable joints, none at all. */
int chain_from_urdf(struct chain *c, const struct urdf_model *m, const char *base, const char *tip, char *err,
	size_t size);

/* Forward kinematics at joint positions q[0..n). */
void chain_fk(const struct chain *c, const double *q, struct chain_state *s);

/* The 6 x n Jacobian of the state s (row-major, J[r * n + i]): rows 0-2
 * the tip origin's linear velocity, rows 3-5 the angular velocity, both in
 * the base frame, per unit velocity of joint i. */
void chain_jacobian(const struct chain *c, const struct chain_state *s, double *J);

/* qdot[0..n) = J^T (J J^T + lambda^2 I)^-1 twist, solved as a 6 x 6
 * Cholesky system. Returns 0; CHAIN_DLS_SINGULAR (qdot set to 0) when
 * J J^T + lambda^2 I is not clearly positive definite (a pivot below 1e-12
 * of its largest diagonal: lambda 0, or lambda^2 that small, at a
 * singularity or with fewer than 6 joints); CHAIN_DLS_OVERFLOW (qdot set
 * to 0) when the result is not finite (a twist near the double range). */
enum { CHAIN_DLS_SINGULAR = -1,
	CHAIN_DLS_OVERFLOW = -2 };
int chain_dls(const struct chain *c, const double *J, double lambda, const double twist[6], double *qdot);

/* twist[0..6) = J qdot. */
void chain_twist(const struct chain *c, const double *J, const double *qdot, double twist[6]);

#endif
