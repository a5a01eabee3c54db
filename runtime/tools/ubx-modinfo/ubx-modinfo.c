/* ubx-modinfo.c: prints the block catalog of modules, as JSON (-json, the
 * format of docs/catalog.md) or for people. With no module named, every
 * module on the module path. stdtypes is always loaded first: other
 * modules' struct types are built of its types. */
#include <dirent.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ubx/ubx.h>

static void usage(FILE *out)
{
	fprintf(out, "usage: ubx-modinfo [-json] [MODULE...]\n"
		     "  Prints the types and block types of the modules (import names, or\n"
		     "  paths of .so files); without MODULE, of every module on the module\n"
		     "  path (UBX_MODULES, then the modules beside libubx).\n"
		     "  -json  the block catalog as JSON (docs/catalog.md)\n");
}

/* Loads one module; on failure prints why, naming it, and returns 1. */
static int load(ubx_node_t *nd, const char *name)
{
	int ret = ubx_module_load(nd, name);

	if (ret) {
		fprintf(stderr, "ubx-modinfo: module '%s': %s (%s)\n", name, ubx_strerror(ret),
			ubx_node_last_error(nd));
		return 1;
	}
	return 0;
}

static int cmp_str(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every NAME.so on the module path, each import name once, sorted. Returns
 * the count, or -1 (message printed) when out of memory. */
static long find_all(const ubx_node_t *nd, char ***names)
{
	size_t n = 0, i, d;
	char **v = NULL;

	for (d = 0; d < ubx_node_num_module_dirs(nd); d++) {
		DIR *dir = opendir(ubx_node_module_dir(nd, d));
		struct dirent *e;

		while (dir && (e = readdir(dir))) {
			size_t len = strlen(e->d_name);
			char *name, **grown;
			int seen = 0;

			if (len <= 3 || strcmp(e->d_name + len - 3, ".so") != 0)
				continue;
			for (i = 0; i < n && !seen; i++)
				seen = strncmp(v[i], e->d_name, len - 3) == 0 && v[i][len - 3] == '\0';
			if (seen)
				continue;
			name = strndup(e->d_name, len - 3);
			grown = realloc(v, (n + 1) * sizeof(*v));
			if (!name || !grown) {
				free(name);
				free(grown ? grown : v);
				closedir(dir);
				fprintf(stderr, "ubx-modinfo: out of memory\n");
				return -1;
			}
			v = grown;
			v[n++] = name;
		}
		if (dir)
			closedir(dir);
	}
	qsort(v, n, sizeof(*v), cmp_str);
	*names = v;
	return (long)n;
}

static void print_port_dir(const char *dir, const char *type, size_t len)
{
	printf(" %s %s[%zu]", dir, type ? type : "(type_config)", len ? len : 1);
}

/* The human-readable form: one paragraph per block type. */
static void print_text(const ubx_node_t *nd)
{
	size_t i;

	printf("modules:");
	for (i = 0; i < ubx_num_modules(nd); i++)
		printf(" %s", ubx_module_name(nd, i));
	printf("\n\ntypes:\n");
	for (i = 0; i < ubx_num_types(nd); i++) {
		const ubx_type_t *t = ubx_type_at(nd, i);
		size_t f;

		printf("  %-28s %3zu bytes  [%s]\n", t->name, t->size, ubx_type_module(nd, t));
		for (f = 0; f < t->num_fields; f++)
			printf("      %s: %s[%zu] @%zu\n", t->fields[f].name, t->fields[f].type_name, t->fields[f].len,
				t->fields[f].offset);
	}
	for (i = 0; i < ubx_num_protos(nd); i++) {
		const ubx_proto_t *p = ubx_proto_at(nd, i);
		const ubx_proto_port_t *pp;
		const ubx_proto_config_t *pc;

		printf("\n%s (%s%s%s) [%s]\n  %s\n", p->name, p->kind == UBX_BLOCK_IBLOCK ? "iblock" : "cblock",
			(p->attrs & UBX_BLOCK_ATTR_TRIGGER) ? ", trigger" : "",
			(p->attrs & UBX_BLOCK_ATTR_ACTIVE) ? ", active" : "", ubx_proto_module(nd, p),
			p->doc ? p->doc : "");
		for (pp = p->ports; pp && pp->name; pp++) {
			printf("  port %s:", pp->name);
			if (pp->in_type_name || (pp->type_config && pp->in_len))
				print_port_dir("in", pp->in_type_name, pp->in_len);
			if (pp->out_type_name || (pp->type_config && pp->out_len))
				print_port_dir("out", pp->out_type_name, pp->out_len);
			if (pp->type_config)
				printf(", type from %s", pp->type_config);
			if (pp->len_config)
				printf(", length from %s", pp->len_config);
			printf("%s  %s\n", (pp->flags & UBX_PORT_DYN) ? ", dynamic" : "", pp->doc ? pp->doc : "");
		}
		for (pc = p->configs; pc && pc->name; pc++) {
			printf("  config %s%s: %s [%u..", pc->name, pc->count_config ? "<n>" : "",
				pc->type_name ? pc->type_name : "(type_config)", pc->min);
			if (pc->max)
				printf("%u]", pc->max);
			else
				printf("]");
			if (pc->attrs & UBX_CONFIG_CONST)
				printf(" const");
			if (pc->type_config)
				printf(", type from %s", pc->type_config);
			if (pc->len_config)
				printf(", max from %s", pc->len_config);
			if (pc->count_config)
				printf(", n from %s", pc->count_config);
			printf("  %s\n", pc->doc ? pc->doc : "");
		}
	}
}

int main(int argc, char **argv)
{
	char node_name[32], path[PATH_MAX];
	int json = 0, first = 1, status = 0, err, i;
	char **all = NULL;
	long n = 0;
	ubx_node_t *nd;

	for (; first < argc && argv[first][0] == '-'; first++) {
		if (strcmp(argv[first], "-json") == 0) {
			json = 1;
		} else if (strcmp(argv[first], "-h") == 0 || strcmp(argv[first], "--help") == 0) {
			usage(stdout);
			return 0;
		} else {
			fprintf(stderr, "ubx-modinfo: unknown option '%s'\n", argv[first]);
			usage(stderr);
			return 1;
		}
	}
	snprintf(node_name, sizeof(node_name), "modinfo-%d", (int)getpid());
	nd = ubx_node_create(node_name, &err);
	if (!nd) {
		fprintf(stderr, "ubx-modinfo: cannot create a node: %s\n", ubx_strerror(err));
		return 1;
	}
	if (ubx_module_find(nd, "stdtypes", path, sizeof(path)) == 0)
		status = load(nd, "stdtypes");
	if (first < argc) {
		for (i = first; i < argc && !status; i++)
			status = load(nd, argv[i]);
	} else {
		n = find_all(nd, &all);
		status = n < 0;
		for (i = 0; i < n && !status; i++)
			status = load(nd, all[i]);
		for (i = 0; i < n; i++)
			free(all[i]);
		free(all);
	}
	if (!status && json) {
		char *catalog = ubx_node_catalog_json(nd);

		if (!catalog || fputs(catalog, stdout) < 0) {
			fprintf(stderr, "ubx-modinfo: %s\n", catalog ? "cannot write the catalog" : "out of memory");
			status = 1;
		}
		free(catalog);
	} else if (!status) {
		print_text(nd);
	}
	ubx_node_destroy(nd);
	return status;
}
