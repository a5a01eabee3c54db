/* frame.c: rigid-body frames, rotations and quaternions of the robot blocks (conventions in frame.h). */
#include "frame.h"

#include <math.h>
#include <string.h>

void frame_identity(struct frame *f)
{
	static const struct frame id = { { 1, 0, 0, 0, 1, 0, 0, 0, 1 }, { 0, 0, 0 } };

	*f = id;
}

void frame_rot_apply(double out[3], const double R[9], const double v[3])
{
	for (int i = 0; i < 3; i++)
		out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

void frame_mul(struct frame *out, const struct frame *a, const struct frame *b)
{
	struct frame r;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r.R[3 * i + j] = a->R[3 * i] * b->R[j] + a->R[3 * i + 1] * b->R[3 + j] +
				a->R[3 * i + 2] * b->R[6 + j];
	frame_rot_apply(r.p, a->R, b->p);
	for (int i = 0; i < 3; i++)
		r.p[i] += a->p[i];
	*out = r;
}

void frame_from_xyz_rpy(struct frame *f, const double xyz[3], const double rpy[3])
{
	double cr = cos(rpy[0]), sr = sin(rpy[0]);
	double cp = cos(rpy[1]), sp = sin(rpy[1]);
	double cy = cos(rpy[2]), sy = sin(rpy[2]);

	/* Rz(y) Ry(p) Rx(r), multiplied out */
	f->R[0] = cy * cp;
	f->R[1] = cy * sp * sr - sy * cr;
	f->R[2] = cy * sp * cr + sy * sr;
	f->R[3] = sy * cp;
	f->R[4] = sy * sp * sr + cy * cr;
	f->R[5] = sy * sp * cr - cy * sr;
	f->R[6] = -sp;
	f->R[7] = cp * sr;
	f->R[8] = cp * cr;
	memcpy(f->p, xyz, sizeof(f->p));
}

void frame_rot_axis_angle(double R[9], const double a[3], double angle)
{
	double c = cos(angle), s = sin(angle), t = 1.0 - c;

	R[0] = c + t * a[0] * a[0];
	R[1] = t * a[0] * a[1] - s * a[2];
	R[2] = t * a[0] * a[2] + s * a[1];
	R[3] = t * a[0] * a[1] + s * a[2];
	R[4] = c + t * a[1] * a[1];
	R[5] = t * a[1] * a[2] - s * a[0];
	R[6] = t * a[0] * a[2] - s * a[1];
	R[7] = t * a[1] * a[2] + s * a[0];
	R[8] = c + t * a[2] * a[2];
}

int frame_quat_normalize(double q[4])
{
	double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	double k;

	if (!(n > 0.0) || !isfinite(n))
		return -1;
	k = q[3] < 0.0 ? -1.0 / n : 1.0 / n;
	for (int i = 0; i < 4; i++)
		q[i] *= k;
	return 0;
}

void frame_quat_from_rot(double q[4], const double R[9])
{
	double tr = R[0] + R[4] + R[8], s;

	/* the largest of w, x, y, z is computed from the diagonal, the
	 * others from the off-diagonal terms: no cancellation near 180 deg */
	if (tr > 0.0) {
		s = 2.0 * sqrt(1.0 + tr);
		q[3] = 0.25 * s;
		q[0] = (R[7] - R[5]) / s;
		q[1] = (R[2] - R[6]) / s;
		q[2] = (R[3] - R[1]) / s;
	} else if (R[0] > R[4] && R[0] > R[8]) {
		s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
		q[3] = (R[7] - R[5]) / s;
		q[0] = 0.25 * s;
		q[1] = (R[1] + R[3]) / s;
		q[2] = (R[2] + R[6]) / s;
	} else if (R[4] > R[8]) {
		s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
		q[3] = (R[2] - R[6]) / s;
		q[0] = (R[1] + R[3]) / s;
		q[1] = 0.25 * s;
		q[2] = (R[5] + R[7]) / s;
	} else {
		s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
		q[3] = (R[3] - R[1]) / s;
		q[0] = (R[2] + R[6]) / s;
		q[1] = (R[5] + R[7]) / s;
		q[2] = 0.25 * s;
	}
	frame_quat_normalize(q);
}

int frame_rot_from_quat(double R[9], const double qin[4])
{
	double q[4] = { qin[0], qin[1], qin[2], qin[3] };
	double x, y, z, w;

	if (frame_quat_normalize(q))
		return -1;
	x = q[0];
	y = q[1];
	z = q[2];
	w = q[3];
	R[0] = 1 - 2 * (y * y + z * z);
	R[1] = 2 * (x * y - z * w);
	R[2] = 2 * (x * z + y * w);
	R[3] = 2 * (x * y + z * w);
	R[4] = 1 - 2 * (x * x + z * z);
	R[5] = 2 * (y * z - x * w);
	R[6] = 2 * (x * z - y * w);
	R[7] = 2 * (y * z + x * w);
	R[8] = 1 - 2 * (x * x + y * y);
	return 0;
}

double frame_quat_error(double rotvec[3], const double to[4], const double from[4])
{
	/* e = to * conj(from), Hamilton product with (x y z w) storage */
	double ax = -from[0], ay = -from[1], az = -from[2], aw = from[3];
	double e[4], vn, angle, k;

	e[0] = to[3] * ax + to[0] * aw + to[1] * az - to[2] * ay;
	e[1] = to[3] * ay - to[0] * az + to[1] * aw + to[2] * ax;
	e[2] = to[3] * az + to[0] * ay - to[1] * ax + to[2] * aw;
	e[3] = to[3] * aw - to[0] * ax - to[1] * ay - to[2] * az;
	if (e[3] < 0.0) /* the shorter way round */
		for (int i = 0; i < 4; i++)
			e[i] = -e[i];
	vn = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
	angle = 2.0 * atan2(vn, e[3]);
	/* angle / sin(angle / 2), with its limit 2 at 0 */
	k = vn > 1e-12 ? angle / vn : 2.0;
	for (int i = 0; i < 3; i++)
		rotvec[i] = k * e[i];
	return angle;
}

void frame_cross(double out[3], const double a[3], const double b[3])
{
	out[0] = a[1] * b[2] - a[2] * b[1];
	out[1] = a[2] * b[0] - a[0] * b[2];
	out[2] = a[0] * b[1] - a[1] * b[0];
}
