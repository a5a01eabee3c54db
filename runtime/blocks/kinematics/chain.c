/* chain.c: the serial chain of a URDF tree, its forward kinematics, Jacobian and damped least-squares inverse. */
#include "chain.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ubx/ubx.h>

/* Appends "'name'" (", " first unless it is the first) to buf, cutting
 * long lists with "...". */
static void chain_list_add(char *buf, size_t size, const char *name)
{
	size_t len = strlen(buf);

	if (len + strlen(name) + 8 >= size) {
		if (len + 5 < size && (len < 3 || strcmp(buf + len - 3, "...") != 0))
			strcat(buf, ", ...");
		return;
	}
	snprintf(buf + len, size - len, "%s'%s'", len ? ", " : "", name);
}

/* Whether link l is `base` or below it (walks up at most num_links
 * joints: a cycle of joints is never below anything). */
static int chain_below(const struct urdf_model *m, long l, long base)
{
	for (size_t steps = 0; l >= 0 && steps <= m->num_links; steps++) {
		if (l == base)
			return 1;
		l = m->links[l].parent_joint < 0 ? -1 : m->joints[m->links[l].parent_joint].parent;
	}
	return 0;
}

enum { CHAIN_PARENT = 1,
	CHAIN_BELOW = 2,
	CHAIN_NOT_BELOW = 4 };

/* chain_below for every leaf in linear time overall: the answer is kept
 * in state[] (CHAIN_BELOW / CHAIN_NOT_BELOW) for every link passed on the
 * way up, so no link is walked twice. A walk longer than num_links is a
 * cycle: not below. */
static int chain_below_memo(const struct urdf_model *m, long l, long base, unsigned char *state)
{
	long start = l, up;
	size_t steps = 0;
	int below = 0;

	for (; l >= 0 && steps <= m->num_links; steps++) {
		if (l == base || (state[l] & CHAIN_BELOW)) {
			below = 1;
			break;
		}
		if (state[l] & CHAIN_NOT_BELOW)
			break;
		l = m->links[l].parent_joint < 0 ? -1 : m->joints[m->links[l].parent_joint].parent;
	}
	/* the same links again, marked (as far as the walk went) */
	for (l = start, up = 0; l >= 0 && (size_t)up < steps; up++) {
		state[l] |= below ? CHAIN_BELOW : CHAIN_NOT_BELOW;
		l = m->links[l].parent_joint < 0 ? -1 : m->joints[m->links[l].parent_joint].parent;
	}
	return below;
}

/* The index of the link the config `config` names, or -1 with the
 * reason in err. */
static long chain_named_link(const struct urdf_model *m, const char *config, const char *name, char *err,
	size_t size)
{
	long l = urdf_link_find(m, name);

	if (l < 0)
		snprintf(err, size, "config %s: no link '%s' in %s", config, name, m->path);
	return l;
}

/* The link named by a config (name) or the single root link. Returns its
 * index, or -1 with the reason in err. */
static long chain_pick_base(const struct urdf_model *m, const char *name, char *err, size_t size)
{
	char list[160] = "";
	long found = -1, count = 0;

	if (name && *name)
		return chain_named_link(m, "base_link", name, err, size);
	for (size_t i = 0; i < m->num_links; i++) {
		if (m->links[i].parent_joint < 0) {
			found = (long)i;
			count++;
			chain_list_add(list, sizeof(list), m->links[i].name);
		}
	}
	if (count == 1)
		return found;
	if (count == 0)
		snprintf(err, size, "%s: no root link (%s)", m->path,
			m->num_links ? "the joints form a cycle" : "no <link> at all");
	else
		snprintf(err, size, "%s: %ld root links (%s): set base_link", m->path, count, list);
	return -1;
}

/* The link named by a config (name) or the single leaf below base.
 * Returns its index, or -1 with the reason in err. */
static long chain_pick_tip(const struct urdf_model *m, const char *name, long base, char *err, size_t size)
{
	char list[160] = "";
	long found = -1, count = 0;

	unsigned char *state; /* per link: bit 0 a parent of some joint, bits 1-2 below base (CHAIN_*) */

	if (name && *name)
		return chain_named_link(m, "tip_link", name, err, size);
	state = calloc(m->num_links ? m->num_links : 1, 1);
	if (!state) {
		snprintf(err, size, "%s: out of memory", m->path);
		return -1;
	}
	for (size_t j = 0; j < m->num_joints; j++)
		state[m->joints[j].parent] |= CHAIN_PARENT;
	for (size_t i = 0; i < m->num_links; i++) {
		if (!(state[i] & CHAIN_PARENT) && chain_below_memo(m, (long)i, base, state)) {
			found = (long)i;
			count++;
			chain_list_add(list, sizeof(list), m->links[i].name);
		}
	}
	free(state);
	if (count == 1)
		return found;
	snprintf(err, size, "%s: %ld leaf links below '%s'%s%s%s: set tip_link", m->path, count,
		m->links[base].name, count ? " (" : "", list, count ? ")" : "");
	return -1;
}

/* Folds the joints base..tip (joints[0..len), base first) into c. Returns
 * 0, or UBX_ECONFIG_VALUE with the reason in err. */
static int chain_fold(struct chain *c, const struct urdf_model *m, const long *joints, size_t len, char *err,
	size_t size)
{
	struct frame acc, origin;

	memset(c, 0, sizeof(*c));
	frame_identity(&acc);
	for (size_t k = 0; k < len; k++) {
		const struct urdf_joint *j = &m->joints[joints[k]];

		frame_from_xyz_rpy(&origin, j->xyz, j->rpy);
		frame_mul(&acc, &acc, &origin);
		if (j->type == URDF_FIXED)
			continue;
		if (c->n == CHAIN_MAX_JOINTS) {
			snprintf(err, size, "%s: more than %d movable joints between '%s' and '%s'", m->path,
				CHAIN_MAX_JOINTS, m->links[m->joints[joints[0]].parent].name,
				m->links[m->joints[joints[len - 1]].child].name);
			return UBX_ECONFIG_VALUE;
		}
		c->pre[c->n] = acc;
		memcpy(c->axis[c->n], j->axis, sizeof(c->axis[0]));
		c->prismatic[c->n] = j->type == URDF_PRISMATIC;
		c->n++;
		frame_identity(&acc);
	}
	c->tip = acc;
	if (c->n == 0) {
		snprintf(err, size, "%s: no movable joint between '%s' and '%s'", m->path,
			m->links[m->joints[joints[0]].parent].name, m->links[m->joints[joints[len - 1]].child].name);
		return UBX_ECONFIG_VALUE;
	}
	return UBX_OK;
}

int chain_from_urdf(struct chain *c, const struct urdf_model *m, const char *base_name, const char *tip_name,
	char *err, size_t size)
{
	long base = chain_pick_base(m, base_name, err, size), tip, l;
	long *joints;
	size_t len = 0;
	int ret;

	if (base < 0)
		return UBX_ECONFIG_VALUE;
	tip = chain_pick_tip(m, tip_name, base, err, size);
	if (tip < 0)
		return UBX_ECONFIG_VALUE;
	if (tip == base) {
		snprintf(err, size, "%s: base link and tip link are both '%s'", m->path, m->links[base].name);
		return UBX_ECONFIG_VALUE;
	}
	if (!chain_below(m, tip, base)) {
		for (l = tip; m->links[l].parent_joint >= 0 && len <= m->num_links; len++)
			l = m->joints[m->links[l].parent_joint].parent;
		snprintf(err, size, "%s: link '%s' is not below base link '%s' (the chain up from '%s' ends at '%s')",
			m->path, m->links[tip].name, m->links[base].name, m->links[tip].name,
			m->links[l].name);
		return UBX_ECONFIG_VALUE;
	}
	joints = malloc(m->num_links * sizeof(*joints));
	if (!joints) {
		snprintf(err, size, "%s: out of memory", m->path);
		return UBX_ENOMEM;
	}
	/* tip up to base, then reversed */
	for (l = tip; l != base; l = m->joints[joints[len++]].parent)
		joints[len] = m->links[l].parent_joint;
	for (size_t i = 0; i < len / 2; i++) {
		long t = joints[i];

		joints[i] = joints[len - 1 - i];
		joints[len - 1 - i] = t;
	}
	ret = chain_fold(c, m, joints, len, err, size);
	free(joints);
	return ret;
}

void chain_fk(const struct chain *c, const double *q, struct chain_state *s)
{
	struct frame t, motion;

	frame_identity(&t);
	for (size_t i = 0; i < c->n; i++) {
		frame_mul(&t, &t, &c->pre[i]);
		frame_rot_apply(s->z[i], t.R, c->axis[i]);
		memcpy(s->o[i], t.p, sizeof(s->o[i]));
		if (c->prismatic[i]) {
			frame_identity(&motion);
			for (int k = 0; k < 3; k++)
				motion.p[k] = c->axis[i][k] * q[i];
		} else {
			frame_rot_axis_angle(motion.R, c->axis[i], q[i]);
			memset(motion.p, 0, sizeof(motion.p));
		}
		frame_mul(&t, &t, &motion);
	}
	frame_mul(&s->tip, &t, &c->tip);
}

void chain_jacobian(const struct chain *c, const struct chain_state *s, double *J)
{
	size_t n = c->n;

	for (size_t i = 0; i < n; i++) {
		double lin[3], r[3];

		if (c->prismatic[i]) {
			memcpy(lin, s->z[i], sizeof(lin));
		} else {
			for (int k = 0; k < 3; k++)
				r[k] = s->tip.p[k] - s->o[i][k];
			frame_cross(lin, s->z[i], r);
		}
		for (int k = 0; k < 3; k++) {
			J[k * n + i] = lin[k];
			J[(k + 3) * n + i] = c->prismatic[i] ? 0.0 : s->z[i][k];
		}
	}
}

void chain_twist(const struct chain *c, const double *J, const double *qdot, double twist[6])
{
	for (int r = 0; r < 6; r++) {
		twist[r] = 0.0;
		for (size_t i = 0; i < c->n; i++)
			twist[r] += J[r * c->n + i] * qdot[i];
	}
}

int chain_dls(const struct chain *c, const double *J, double lambda, const double twist[6], double *qdot)
{
	size_t n = c->n;
	double A[6][6], y[6], scale = 0.0;
	int finite = 1;

	for (int r = 0; r < 6; r++) {
		for (int k = 0; k <= r; k++) {
			double sum = r == k ? lambda * lambda : 0.0;

			for (size_t i = 0; i < n; i++)
				sum += J[r * n + i] * J[k * n + i];
			A[r][k] = sum;
		}
		scale = fmax(scale, A[r][r]);
	}
	/* Cholesky A = L L^T in the lower triangle; a pivot that is not
	 * clearly positive (relative to A's largest diagonal) means A is
	 * singular: no well-defined answer, so no motion */
	for (int k = 0; k < 6; k++) {
		double d = A[k][k];

		for (int m = 0; m < k; m++)
			d -= A[k][m] * A[k][m];
		if (!(d > 1e-12 * scale) || !isfinite(d)) {
			for (size_t i = 0; i < n; i++)
				qdot[i] = 0.0;
			return CHAIN_DLS_SINGULAR;
		}
		A[k][k] = sqrt(d);
		for (int r = k + 1; r < 6; r++) {
			double v = A[r][k];

			for (int m = 0; m < k; m++)
				v -= A[r][m] * A[k][m];
			A[r][k] = v / A[k][k];
		}
	}
	for (int r = 0; r < 6; r++) { /* L y' = twist */
		double v = twist[r];

		for (int m = 0; m < r; m++)
			v -= A[r][m] * y[m];
		y[r] = v / A[r][r];
	}
	for (int r = 5; r >= 0; r--) { /* L^T y = y' */
		double v = y[r];

		for (int m = r + 1; m < 6; m++)
			v -= A[m][r] * y[m];
		y[r] = v / A[r][r];
	}
	for (size_t i = 0; i < n; i++) {
		qdot[i] = 0.0;
		for (int r = 0; r < 6; r++)
			qdot[i] += J[r * n + i] * y[r];
		finite = finite && isfinite(qdot[i]);
	}
	if (!finite) { /* overflow (inf - inf is NaN): no motion, never inf */
		for (size_t i = 0; i < n; i++)
			qdot[i] = 0.0;
		return CHAIN_DLS_OVERFLOW;
	}
	return 0;
}
