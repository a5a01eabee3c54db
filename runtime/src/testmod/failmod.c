/* failmod.c: module failmod, whose init registers a type and a prototype
 * and then fails: the core must leave nothing of it behind. */
#include <ubx/block.h>

struct fail_pair {
	double a;
};

static const ubx_field_t fail_fields[] = {
	UBX_FIELD(struct fail_pair, a, "double"),
};

static const ubx_type_t fail_type = UBX_STRUCT_TYPE(struct fail_pair, "struct fail_pair", fail_fields, "");

static const ubx_proto_t fail_proto = { .name = "fail/block", .kind = UBX_BLOCK_CBLOCK };

UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	int ret = ubx_type_register(nd, &fail_type);

	if (!ret)
		ret = ubx_proto_register(nd, &fail_proto);
	return ret ? ret : UBX_ECONFIG_VALUE;
}
