/* frame.h: rigid-body frames, rotations and quaternions of the robot blocks (kinematics, cart_trajgen).
 *
 * Conventions (docs/robot.md): a rotation matrix is row-major double[9];
 * a frame {R, p} maps child coordinates to parent ones: x_parent = R x + p.
 * A quaternion is double[4] in the order x, y, z, w (the order of the pose
 * ports: [x y z qx qy qz qw]). Every function is pure: no allocation, no
 * system call, safe on the step path. */
#ifndef UBX_ROBOT_FRAME_H
#define UBX_ROBOT_FRAME_H

struct frame {
	double R[9];
	double p[3];
};

/* The identity frame. */
void frame_identity(struct frame *f);

/* out = a * b (b expressed in a's child frame); out may alias a or b. */
void frame_mul(struct frame *out, const struct frame *a, const struct frame *b);

/* The frame of a URDF <origin xyz rpy>: translation xyz, rotation
 * Rz(yaw) * Ry(pitch) * Rx(roll) (fixed axes x, y, z, in that order). */
void frame_from_xyz_rpy(struct frame *f, const double xyz[3], const double rpy[3]);

/* R = rotation by angle (rad) about the unit vector axis (Rodrigues). */
void frame_rot_axis_angle(double R[9], const double axis[3], double angle);

/* The unit quaternion (x y z w, w >= 0) of the rotation matrix R. */
void frame_quat_from_rot(double q[4], const double R[9]);

/* The rotation matrix of the quaternion q (x y z w), normalised first.
 * Returns 0, or -1 (R untouched) when q's norm is 0 or not finite. */
int frame_rot_from_quat(double R[9], const double q[4]);

/* The rotation taking orientation `from` to orientation `to` (both unit
 * quaternions, x y z w), both in the base frame: err = to * from^-1, the
 * shorter way round. Writes the rotation vector axis * angle (angle in
 * [0, pi]) into rotvec and returns the angle. */
double frame_quat_error(double rotvec[3], const double to[4], const double from[4]);

/* Normalises q (x y z w) in place and makes w >= 0 (q and -q are the same
 * orientation). Returns 0, or -1 (q untouched) when its norm is 0 or not
 * finite. */
int frame_quat_normalize(double q[4]);

/* a x b into out (out must not alias a or b). */
void frame_cross(double out[3], const double a[3], const double b[3]);

/* R v into out (out must not alias v). */
void frame_rot_apply(double out[3], const double R[9], const double v[3]);

#endif
