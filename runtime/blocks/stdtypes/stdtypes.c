/* stdtypes.c: module stdtypes, the basic C types under their C names, the
 * block pointer trigger chains carry, struct ubx_tstat and struct
 * ubx_timespec (a time stamp in a struct, as ubx/threshold's events hold it;
 * microblx's stdtypes has it too). */
#include <ubx/block.h>

#define STDTYPES_BASIC(suffix, ctype, tname) UBX_BASIC_TYPE(ctype, tname, "C " tname),

static const ubx_field_t tstat_fields[] = {
	UBX_FIELD_ARRAY(struct ubx_tstat, id, "char"),
	UBX_FIELD(struct ubx_tstat, cnt, "uint64_t"),
	UBX_FIELD(struct ubx_tstat, min_ns, "int64_t"),
	UBX_FIELD(struct ubx_tstat, max_ns, "int64_t"),
	UBX_FIELD(struct ubx_tstat, sum_ns, "int64_t"),
};

static const ubx_field_t timespec_fields[] = {
	UBX_FIELD(struct ubx_timespec, sec, "int64_t"),
	UBX_FIELD(struct ubx_timespec, nsec, "int64_t"),
};

/* Registered in this order: struct ubx_tstat's fields need their types. */
static const ubx_type_t stdtypes_types[] = {
	UBX_BASIC_TYPES(STDTYPES_BASIC)
		UBX_BASIC_TYPE(ubx_block_t *, "ubx_block_t*",
			"a block, as trigger chains hold it (the launcher writes one for \"#name\")"),
	UBX_STRUCT_TYPE(struct ubx_tstat, "struct ubx_tstat", tstat_fields,
		"timing statistics of a block or a trigger chain: step count and durations"),
	UBX_STRUCT_TYPE(struct ubx_timespec, "struct ubx_timespec", timespec_fields,
		"a time: seconds and nanoseconds (ubx_gettime: CLOCK_MONOTONIC)"),
};

/* Fails like ubx_type_register (UBX_EEXIST when another module registered
 * one of these names); the core then unloads the module. */
UBX_MODULE_EXPORT int ubx_module_init(ubx_node_t *nd)
{
	return ubx_types_register(nd, stdtypes_types, UBX_ARRAY_LEN(stdtypes_types));
}
