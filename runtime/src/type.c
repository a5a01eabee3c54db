/* type.c: the type registry (basic and struct types with field reflection)
 * and reading integer values of any registered integer type. */
#include <limits.h>
#include <string.h>

#include "internal.h"

/* The integer types whose values the core reads itself (len_config,
 * count_config, loglevel): their names and whether they are signed. */
static const struct {
	const char *name;
	bool is_signed;
} ubx_int_types[] = {
	{ "signed char", true },
	{ "unsigned char", false },
	{ "short", true },
	{ "unsigned short", false },
	{ "int", true },
	{ "unsigned int", false },
	{ "long", true },
	{ "unsigned long", false },
	{ "long long", true },
	{ "unsigned long long", false },
	{ "int8_t", true },
	{ "uint8_t", false },
	{ "int16_t", true },
	{ "uint16_t", false },
	{ "int32_t", true },
	{ "uint32_t", false },
	{ "int64_t", true },
	{ "uint64_t", false },
	{ "size_t", false },
};

/* -1 when name is not an integer type. */
static int int_type_index(const char *name)
{
	size_t i;

	for (i = 0; i < sizeof(ubx_int_types) / sizeof(ubx_int_types[0]); i++)
		if (strcmp(ubx_int_types[i].name, name) == 0)
			return (int)i;
	return -1;
}

bool ubx__is_int_type_name(const char *name)
{
	return name && int_type_index(name) >= 0;
}

/* The value is read by size, since the C type behind a name is fixed by the
 * module that registered it (stdtypes registers sizeof of the C type). */
int ubx__int_value(const ubx_type_t *type, const void *ptr, long long *out)
{
	int i = int_type_index(type->name);
	uint64_t u = 0;

	if (i < 0)
		return UBX_EINVALID_TYPE;
	switch (type->size) {
	case 1: {
		uint8_t v;
		memcpy(&v, ptr, 1);
		u = v;
		break;
	}
	case 2: {
		uint16_t v;
		memcpy(&v, ptr, 2);
		u = v;
		break;
	}
	case 4: {
		uint32_t v;
		memcpy(&v, ptr, 4);
		u = v;
		break;
	}
	case 8: {
		memcpy(&u, ptr, 8);
		break;
	}
	default:
		return UBX_EINVALID_TYPE;
	}
	if (ubx_int_types[i].is_signed) {
		unsigned bits = (unsigned)type->size * 8;
		int64_t s;

		if (bits < 64 && (u >> (bits - 1)) & 1)
			u |= ~(uint64_t)0 << bits;
		memcpy(&s, &u, sizeof(s));
		*out = s;
		return UBX_OK;
	}
	if (u > (uint64_t)LLONG_MAX)
		return UBX_EOVERFLOW;
	*out = (long long)u;
	return UBX_OK;
}

/* Checks a struct type's fields: each names a registered type and lies
 * within the struct. UBX_ENOTYPE or UBX_EINVALID_ARG (logged). */
static int type_check_fields(ubx_node_t *nd, const ubx_type_t *t)
{
	size_t i;

	if (t->num_fields > 0 && !t->fields)
		return ubx__fail(nd, NULL, UBX_EINVALID_ARG, "type '%s': num_fields without fields", t->name);
	for (i = 0; i < t->num_fields; i++) {
		const ubx_field_t *f = &t->fields[i];
		const ubx_type_t *ft;

		if (!f->name || !*f->name || !f->type_name || f->len == 0)
			return ubx__fail(nd, NULL, UBX_EINVALID_ARG,
				"type '%s': field %zu needs a name, a type and a len >= 1", t->name, i);
		ft = ubx_type_get(nd, f->type_name);
		if (!ft)
			return ubx__fail(nd, NULL, UBX_ENOTYPE,
				"type '%s': field '%s' has unregistered type '%s' (load its module first)",
				t->name, f->name, f->type_name);
		if (f->offset > t->size || ft->size * f->len > t->size - f->offset)
			return ubx__fail(nd, NULL, UBX_EINVALID_ARG, "type '%s': field '%s' lies outside its %zu bytes",
				t->name, f->name, t->size);
	}
	return UBX_OK;
}

/* UBX_EINVALID_ARG (bad declaration), UBX_EEXIST (name taken), UBX_ENOTYPE
 * (field of an unregistered type), UBX_ENOMEM; nothing registered then. */
int ubx_type_register(ubx_node_t *nd, const ubx_type_t *type)
{
	int ret;

	if (!nd || !type || !type->name || !*type->name || type->size == 0 ||
		(type->type_class != UBX_TYPE_BASIC && type->type_class != UBX_TYPE_STRUCT))
		return ubx__fail(nd, NULL, UBX_EINVALID_ARG, "type '%s': needs a name, a size and a class",
			type && type->name ? type->name : "(null)");
	if (ubx_type_get(nd, type->name))
		return ubx__fail(nd, NULL, UBX_EEXIST, "type '%s' is already registered (by module '%s')",
			type->name, ubx_type_module(nd, ubx_type_get(nd, type->name)));
	ret = type_check_fields(nd, type);
	if (ret)
		return ret;
	return ubx__reg_add(nd, &nd->types, &nd->num_types, &nd->type_index, type, type->name);
}

const ubx_type_t *ubx__type_get_n(const ubx_node_t *nd, const char *name, size_t n)
{
	return ubx__name_index_get_n(&nd->type_index, name, n);
}

/* NULL when unknown. */
const ubx_type_t *ubx_type_get(const ubx_node_t *nd, const char *name)
{
	return name ? ubx__type_get_n(nd, name, strlen(name)) : NULL;
}

size_t ubx_num_types(const ubx_node_t *nd)
{
	return nd->num_types;
}

/* NULL when i is out of range. */
const ubx_type_t *ubx_type_at(const ubx_node_t *nd, size_t i)
{
	return i < nd->num_types ? nd->types[i].item : NULL;
}

const char *ubx_type_module(const ubx_node_t *nd, const ubx_type_t *type)
{
	return ubx__reg_module(nd->types, nd->num_types, type);
}
