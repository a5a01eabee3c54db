/* urdf.c: reads a URDF file's kinematic tree with expat (what is kept: urdf.h). */
#include "urdf.h"

#include <errno.h>
#include <expat.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ubx/ubx.h>

/* A joint's link names until every link is known (links may follow the
 * joints that name them). */
struct urdf_ref {
	char *parent, *child;
	long parent_line, child_line;
};

/* Names to indices while a file is read (links, joints): open addressing
 * over FNV-1a hashes, so that reading n links and joints is linear (a
 * search per name made 40,000 links take 20 s). slots[k] is an index + 1,
 * 0 when free; the table is at most half full. */
struct urdf_index {
	size_t *slots;
	size_t cap; /* a power of two, or 0 */
	size_t count;
};

struct urdf_parse {
	XML_Parser xp;
	struct urdf_model *m;
	struct urdf_index link_names, joint_names;
	struct urdf_ref *refs; /* one per joint */
	size_t cap_links, cap_joints, cap_refs;
	int depth;  /* of the element being read: <robot> is 1 */
	long joint; /* the top-level <joint> being read, else -1 */
	char *err;
	size_t size;
	int ret;
};

/* Records the first error as "PATH:LINE: ..." (no line when line <= 0)
 * and stops the parser. */
static void urdf_fail(struct urdf_parse *ps, int code, long line, const char *fmt, ...)
	__attribute__((format(printf, 4, 5)));
static void urdf_fail(struct urdf_parse *ps, int code, long line, const char *fmt, ...)
{
	va_list ap;
	int n;

	if (ps->ret)
		return;
	ps->ret = code;
	n = line > 0 ? snprintf(ps->err, ps->size, "%s:%ld: ", ps->m->path, line)
		     : snprintf(ps->err, ps->size, "%s: ", ps->m->path);
	if (n >= 0 && (size_t)n < ps->size) {
		char msg[512];
		size_t o = (size_t)n;

		va_start(ap, fmt);
		vsnprintf(msg, sizeof(msg), fmt, ap);
		va_end(ap);
		/* names from the file may hold control bytes: \DDD, one line */
		for (const char *c = msg; *c && o + 5 < ps->size; c++) {
			unsigned char b = (unsigned char)*c;

			if (b < 0x20 || b == 0x7f)
				o += (size_t)snprintf(ps->err + o, ps->size - o, "\\%03u", b);
			else
				ps->err[o++] = (char)b;
		}
		ps->err[o] = '\0';
	}
	if (ps->xp)
		XML_StopParser(ps->xp, XML_FALSE);
}

/* The value of attribute name, or NULL. */
static const char *urdf_attr(const XML_Char **attrs, const char *name)
{
	for (; attrs[0]; attrs += 2)
		if (strcmp(attrs[0], name) == 0)
			return attrs[1];
	return NULL;
}

/* arr (capacity *cap elements of elem bytes, n used) with room for one
 * more: arr itself, or its grown copy (the new part zeroed). NULL when out
 * of memory (arr and *cap unchanged). */
static void *urdf_grow(void *arr, size_t *cap, size_t n, size_t elem)
{
	size_t ncap = *cap ? 2 * *cap : 8;
	char *p;

	if (n < *cap)
		return arr;
	p = realloc(arr, ncap * elem);
	if (!p)
		return NULL;
	memset(p + *cap * elem, 0, (ncap - *cap) * elem);
	*cap = ncap;
	return p;
}

/* Three numbers separated by white space into v; attr NULL keeps v.
 * Fails (recorded, -1) on anything else. */
static int urdf_vec3(struct urdf_parse *ps, const char *attr, const char *what, double v[3])
{
	const char *s = attr;
	char *end;
	double r[3];

	if (!attr)
		return 0;
	for (int i = 0; i < 3; i++) {
		errno = 0;
		r[i] = strtod(s, &end);
		if (end == s || errno == ERANGE || !isfinite(r[i]))
			goto bad;
		s = end;
	}
	while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r')
		s++;
	if (*s)
		goto bad;
	memcpy(v, r, sizeof(r));
	return 0;
bad:
	urdf_fail(ps, UBX_ECONFIG_VALUE, (long)XML_GetCurrentLineNumber(ps->xp),
		"joint '%s': %s '%s': expected 3 numbers", ps->m->joints[ps->joint].name, what, attr);
	return -1;
}

static size_t urdf_hash(const char *s)
{
	uint64_t h = 1469598103934665603ull;

	for (; *s; s++)
		h = (h ^ (unsigned char)*s) * 1099511628211ull;
	return (size_t)h;
}

/* The name of entry i of a model's links or joints. */
typedef const char *(*urdf_name_fn)(const struct urdf_model *m, size_t i);

static const char *urdf_link_name(const struct urdf_model *m, size_t i)
{
	return m->links[i].name;
}

static const char *urdf_joint_name(const struct urdf_model *m, size_t i)
{
	return m->joints[i].name;
}

/* The slot of `name` in idx (its entry, or the free slot where it would
 * go); name_of(m, i) is entry i's name. idx must have room (cap > 0). */
static size_t *urdf_index_slot(const struct urdf_index *idx, const char *name, const struct urdf_model *m,
	urdf_name_fn name_of)
{
	size_t k = urdf_hash(name) & (idx->cap - 1);

	for (;; k = (k + 1) & (idx->cap - 1)) {
		size_t e = idx->slots[k];

		if (!e || strcmp(name_of(m, e - 1), name) == 0)
			return &idx->slots[k];
	}
}

/* The index of the entry called `name` through idx, or -1. */
static long urdf_index_find(const struct urdf_index *idx, const char *name, const struct urdf_model *m,
	urdf_name_fn name_of)
{
	size_t e = idx->cap ? *urdf_index_slot(idx, name, m, name_of) : 0;

	return e ? (long)(e - 1) : -1;
}

/* Adds entry i (not in idx yet). Returns 0, -1 out of memory. */
static int urdf_index_add(struct urdf_index *idx, size_t i, const struct urdf_model *m, urdf_name_fn name_of)
{
	if (2 * (idx->count + 1) > idx->cap) {
		struct urdf_index grown = { NULL, idx->cap ? 2 * idx->cap : 64, 0 };

		grown.slots = calloc(grown.cap, sizeof(*grown.slots));
		if (!grown.slots)
			return -1;
		for (size_t k = 0; k < idx->cap; k++) {
			size_t e = idx->slots[k];

			if (e)
				*urdf_index_slot(&grown, name_of(m, e - 1), m, name_of) = e;
		}
		grown.count = idx->count;
		free(idx->slots);
		*idx = grown;
	}
	*urdf_index_slot(idx, name_of(m, i), m, name_of) = i + 1;
	idx->count++;
	return 0;
}

#define URDF_LINK_NAMES(m) (m), urdf_link_name
#define URDF_JOINT_NAMES(m) (m), urdf_joint_name

/* A <link> under <robot>. Fails (recorded) without a name, for a name
 * defined before, or when out of memory. */
static void urdf_start_link(struct urdf_parse *ps, const XML_Char **attrs, long line)
{
	struct urdf_model *m = ps->m;
	const char *name = urdf_attr(attrs, "name");
	struct urdf_link *links;
	long first;

	if (!name || !*name) {
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "<link> without a name");
		return;
	}
	if (m->num_links && (first = urdf_index_find(&ps->link_names, name, URDF_LINK_NAMES(m))) >= 0) {
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "link '%s' defined twice (first on line %ld)", name,
			m->links[first].line);
		return;
	}
	links = urdf_grow(m->links, &ps->cap_links, m->num_links, sizeof(*links));
	if (links)
		m->links = links;
	if (!links || !(links[m->num_links].name = strdup(name)) ||
		urdf_index_add(&ps->link_names, m->num_links, URDF_LINK_NAMES(m))) {
		if (links)
			free(links[m->num_links].name);
		urdf_fail(ps, UBX_ENOMEM, line, "out of memory");
		return;
	}
	m->links[m->num_links].line = line;
	m->links[m->num_links].parent_joint = -1;
	m->num_links++;
}

/* A <joint> under <robot>: becomes the joint its children describe.
 * Fails (recorded) without a name, for a name defined before, an unknown
 * type, or when out of memory. */
static void urdf_start_joint(struct urdf_parse *ps, const XML_Char **attrs, long line)
{
	static const char *const types[] = { "fixed", "revolute", "continuous", "prismatic" };
	struct urdf_model *m = ps->m;
	const char *name = urdf_attr(attrs, "name"), *type = urdf_attr(attrs, "type");
	struct urdf_joint *j;
	struct urdf_ref *refs;
	long first;
	size_t t;

	if (!name || !*name) {
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "<joint> without a name");
		return;
	}
	if (m->num_joints && (first = urdf_index_find(&ps->joint_names, name, URDF_JOINT_NAMES(m))) >= 0) {
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "joint '%s' defined twice (first on line %ld)", name,
			m->joints[first].line);
		return;
	}
	for (t = 0; type && t < 4 && strcmp(type, types[t]) != 0; t++)
		;
	if (!type || t == 4) {
		urdf_fail(ps, UBX_ECONFIG_VALUE, line,
			"joint '%s': type '%s' not supported (revolute, continuous, prismatic, fixed)", name,
			type ? type : "");
		return;
	}
	j = urdf_grow(m->joints, &ps->cap_joints, m->num_joints, sizeof(*j));
	if (j)
		m->joints = j;
	refs = j ? urdf_grow(ps->refs, &ps->cap_refs, m->num_joints, sizeof(*refs)) : NULL;
	if (refs)
		ps->refs = refs;
	if (!refs || !(m->joints[m->num_joints].name = strdup(name)) ||
		urdf_index_add(&ps->joint_names, m->num_joints, URDF_JOINT_NAMES(m))) {
		if (refs)
			free(m->joints[m->num_joints].name);
		urdf_fail(ps, UBX_ENOMEM, line, "out of memory");
		return;
	}
	j = &m->joints[m->num_joints];
	j->line = line;
	j->type = (enum urdf_joint_type)t;
	j->parent = j->child = -1;
	j->axis[0] = 1.0;
	ps->joint = (long)m->num_joints++;
}

/* <parent link>, <child link>, <origin>, <axis> directly inside a joint;
 * other children are passed over. Fails (recorded) for a missing link
 * name, numbers that are not 3, an axis of length 0, out of memory. */
static void urdf_start_joint_child(struct urdf_parse *ps, const char *el, const XML_Char **attrs, long line)
{
	struct urdf_joint *j = &ps->m->joints[ps->joint];
	struct urdf_ref *r = &ps->refs[ps->joint];
	int parent = strcmp(el, "parent") == 0;

	if (parent || strcmp(el, "child") == 0) {
		const char *link = urdf_attr(attrs, "link");
		char **dst = parent ? &r->parent : &r->child;

		if (!link || !*link) {
			urdf_fail(ps, UBX_ECONFIG_VALUE, line, "joint '%s': <%s> without a link", j->name, el);
			return;
		}
		free(*dst);
		if (!(*dst = strdup(link))) {
			urdf_fail(ps, UBX_ENOMEM, line, "out of memory");
			return;
		}
		*(parent ? &r->parent_line : &r->child_line) = line;
	} else if (strcmp(el, "origin") == 0) {
		if (!urdf_vec3(ps, urdf_attr(attrs, "xyz"), "origin xyz", j->xyz))
			urdf_vec3(ps, urdf_attr(attrs, "rpy"), "origin rpy", j->rpy);
	} else if (strcmp(el, "mimic") == 0) {
		/* a mimic joint follows another: counting it as a joint of its own
		 * would give wrong kinematics without a word */
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "joint '%s': <mimic> joints are not supported", j->name);
	} else if (strcmp(el, "axis") == 0) {
		double a[3] = { j->axis[0], j->axis[1], j->axis[2] }, n;

		if (urdf_vec3(ps, urdf_attr(attrs, "xyz"), "axis xyz", a))
			return;
		n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
		if (!(n > 1e-12)) {
			urdf_fail(ps, UBX_ECONFIG_VALUE, line, "joint '%s': axis of length 0", j->name);
			return;
		}
		for (int i = 0; i < 3; i++)
			j->axis[i] = a[i] / n;
	}
}

/* Dispatches by depth: only <robot>'s children and a joint's children
 * matter. */
static void XMLCALL urdf_on_start(void *ud, const XML_Char *el, const XML_Char **attrs)
{
	struct urdf_parse *ps = ud;
	long line = (long)XML_GetCurrentLineNumber(ps->xp);

	ps->depth++;
	if (strncmp(el, "xacro:", 6) == 0)
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "<%s>: a xacro file, not URDF (expand it with xacro first)", el);
	else if (ps->depth == 1 && strcmp(el, "robot") != 0)
		urdf_fail(ps, UBX_ECONFIG_VALUE, line, "root element <%s>, expected <robot>", el);
	else if (ps->depth == 2 && strcmp(el, "link") == 0)
		urdf_start_link(ps, attrs, line);
	else if (ps->depth == 2 && strcmp(el, "joint") == 0)
		urdf_start_joint(ps, attrs, line);
	else if (ps->depth == 3 && ps->joint >= 0)
		urdf_start_joint_child(ps, el, attrs, line);
}

/* Leaving a top-level element ends the joint being read. */
static void XMLCALL urdf_on_end(void *ud, const XML_Char *el)
{
	struct urdf_parse *ps = ud;

	(void)el;
	if (ps->depth == 2)
		ps->joint = -1;
	ps->depth--;
}

/* Feeds the file to expat. Fails (recorded) when it cannot be read or is
 * not well-formed XML. */
static void urdf_read(struct urdf_parse *ps, FILE *f)
{
	char buf[16384];
	size_t n;

	do {
		n = fread(buf, 1, sizeof(buf), f);
		if (ferror(f)) {
			urdf_fail(ps, UBX_ECONFIG_VALUE, 0, "read error: %s", strerror(errno));
			return;
		}
		if (XML_Parse(ps->xp, buf, (int)n, n == 0) == XML_STATUS_ERROR) {
			if (!ps->ret) /* not stopped by a handler: expat's own error */
				urdf_fail(ps, UBX_ECONFIG_VALUE, (long)XML_GetCurrentLineNumber(ps->xp), "%s",
					XML_ErrorString(XML_GetErrorCode(ps->xp)));
			return;
		}
	} while (n > 0);
}

/* Resolves the joints' link names and checks the tree (each link has at
 * most one parent joint). Fails (recorded) naming the joint. */
static void urdf_link_joints(struct urdf_parse *ps)
{
	struct urdf_model *m = ps->m;

	for (size_t i = 0; i < m->num_joints && !ps->ret; i++) {
		struct urdf_joint *j = &m->joints[i];
		struct urdf_ref *r = &ps->refs[i];

		if (!r->parent || !r->child) {
			urdf_fail(ps, UBX_ECONFIG_VALUE, j->line, "joint '%s': no <%s link=...>", j->name,
				r->parent ? "child" : "parent");
			return;
		}
		j->parent = m->num_links ? urdf_index_find(&ps->link_names, r->parent, URDF_LINK_NAMES(m)) : -1;
		j->child = m->num_links ? urdf_index_find(&ps->link_names, r->child, URDF_LINK_NAMES(m)) : -1;
		if (j->parent < 0 || j->child < 0) {
			int p = j->parent < 0;

			urdf_fail(ps, UBX_ECONFIG_VALUE, p ? r->parent_line : r->child_line,
				"joint '%s': %s link '%s' is not defined", j->name, p ? "parent" : "child",
				p ? r->parent : r->child);
			return;
		}
		if (j->parent == j->child) {
			urdf_fail(ps, UBX_ECONFIG_VALUE, j->line, "joint '%s': link '%s' is its own parent",
				j->name, r->child);
			return;
		}
		if (m->links[j->child].parent_joint >= 0) {
			urdf_fail(ps, UBX_ECONFIG_VALUE, j->line,
				"joint '%s': link '%s' already has the parent joint '%s' (not a tree)", j->name,
				r->child, m->joints[m->links[j->child].parent_joint].name);
			return;
		}
		m->links[j->child].parent_joint = (long)i;
	}
}

int urdf_load(struct urdf_model *m, const char *path, char *err, size_t size)
{
	struct urdf_parse ps = { .m = m, .joint = -1, .err = err, .size = size };
	FILE *f;

	memset(m, 0, sizeof(*m));
	if (!(m->path = strdup(path))) {
		snprintf(err, size, "%s: out of memory", path);
		return UBX_ENOMEM;
	}
	f = fopen(path, "rb");
	if (!f) {
		int e = errno;
		char cwd[512];

		/* a relative path surprises whoever launched from elsewhere: say
		 * where it was looked for */
		if (path[0] != '/' && getcwd(cwd, sizeof(cwd)))
			urdf_fail(&ps, UBX_ECONFIG_VALUE, 0, "cannot open: %s (relative to the working directory %s)",
				strerror(e), cwd);
		else
			urdf_fail(&ps, UBX_ECONFIG_VALUE, 0, "cannot open: %s", strerror(e));
	} else {
		ps.xp = XML_ParserCreate(NULL);
		if (!ps.xp) {
			urdf_fail(&ps, UBX_ENOMEM, 0, "out of memory");
		} else {
			XML_SetUserData(ps.xp, &ps);
			XML_SetElementHandler(ps.xp, urdf_on_start, urdf_on_end);
			urdf_read(&ps, f);
			XML_ParserFree(ps.xp);
			ps.xp = NULL;
		}
		fclose(f);
	}
	if (!ps.ret)
		urdf_link_joints(&ps);
	for (size_t i = 0; i < m->num_joints; i++) {
		free(ps.refs[i].parent);
		free(ps.refs[i].child);
	}
	free(ps.refs);
	free(ps.link_names.slots);
	free(ps.joint_names.slots);
	if (ps.ret)
		urdf_free(m);
	return ps.ret;
}

long urdf_link_find(const struct urdf_model *m, const char *name)
{
	for (size_t i = 0; i < m->num_links; i++)
		if (strcmp(m->links[i].name, name) == 0)
			return (long)i;
	return -1;
}

void urdf_free(struct urdf_model *m)
{
	for (size_t i = 0; i < m->num_links; i++)
		free(m->links[i].name);
	for (size_t i = 0; i < m->num_joints; i++)
		free(m->joints[i].name);
	free(m->links);
	free(m->joints);
	free(m->path);
	memset(m, 0, sizeof(*m));
}
