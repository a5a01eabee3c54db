/* depmod.c: module depmod, whose init loads the module it builds on
 * (stdtypes) before registering its own type. */
#include <ubx/block.h>

struct dep_pair {
	int a;
};

static const ubx_field_t dep_fields[] = {
	UBX_FIELD(struct dep_pair, a, "int"),
};

static const ubx_type_t dep_type = UBX_STRUCT_TYPE(struct dep_pair, "struct dep_pair", dep_fields, "");

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int ret = ubx_module_load(nd, "stdtypes");

	return ret ? ret : ubx_type_register(nd, &dep_type);
}
