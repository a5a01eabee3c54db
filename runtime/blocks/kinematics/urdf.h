/* urdf.h: the kinematic tree of a URDF file (links, joints with origin and axis), read with expat.
 *
 * Only what kinematics needs is kept: <link name> and each top-level
 * <joint name type> with its <parent link>, <child link>, <origin xyz rpy>
 * and <axis xyz>. Everything else (inertia, geometry, limits,
 * transmissions, gazebo tags) is passed over. Set-up code: allocates. */
#ifndef UBX_ROBOT_URDF_H
#define UBX_ROBOT_URDF_H

#include <stddef.h>

enum urdf_joint_type { URDF_FIXED,
	URDF_REVOLUTE,
	URDF_CONTINUOUS,
	URDF_PRISMATIC };

struct urdf_link {
	char *name;
	long line;
	long parent_joint; /* index into joints, -1 for a root */
};

struct urdf_joint {
	char *name;
	long line; /* of the <joint> element */
	enum urdf_joint_type type;
	long parent, child;    /* link indices */
	double xyz[3], rpy[3]; /* <origin>, default 0 */
	double axis[3];        /* <axis>, unit length, default (1, 0, 0) */
};

struct urdf_model {
	char *path;
	struct urdf_link *links;
	size_t num_links;
	struct urdf_joint *joints;
	size_t num_joints;
};

/* Reads the URDF file at path (relative: to the working directory) into m.
 * Returns 0, or a negative ubx_err with a one-line reason in err (size
 * bytes) and m left empty: UBX_ECONFIG_VALUE for a file that cannot be
 * read ("PATH: cannot open: REASON", naming the working directory for a
 * relative path), is not XML ("PATH:LINE: not
 * well-formed (invalid token)", expat's message) or not a kinematic tree
 * ("PATH:LINE: joint 'j2': child link 'x' is not defined", duplicate
 * names, a link with two parents, unknown joint types, bad numbers,
 * <mimic> joints, xacro elements);
 * UBX_ENOMEM. */
int urdf_load(struct urdf_model *m, const char *path, char *err, size_t size);

/* The index of the link called name, or -1. */
long urdf_link_find(const struct urdf_model *m, const char *name);

/* Frees everything urdf_load allocated and empties m (safe on an empty
 * model). */
void urdf_free(struct urdf_model *m);

#endif
