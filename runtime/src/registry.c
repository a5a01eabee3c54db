/* registry.c: what the type and prototype registries share: every entry
 * remembers the module that registered it, so that a module's failure or
 * unloading removes exactly its own entries. */
#include "internal.h"

/* The registration is undone when the index cannot take it, so array and
 * index always hold the same entries. */
int ubx__reg_add(ubx_node_t *nd, struct ubx_reg **regs, size_t *num, struct ubx_name_index *ix,
	const void *item, const char *name)
{
	struct ubx_reg reg = { item, name, nd->loading };
	int ret = ubx__array_push(regs, num, sizeof(reg), &reg);

	if (ret)
		return ret;
	ret = ubx__name_index_add(ix, name, (void *)(uintptr_t)item);
	if (ret)
		ubx__array_remove(regs, num, sizeof(reg), *num - 1);
	return ret;
}

const char *ubx__reg_module(const struct ubx_reg *regs, size_t num, const void *item)
{
	size_t i;

	for (i = 0; i < num; i++)
		if (regs[i].item == item)
			return regs[i].owner ? regs[i].owner->name : "";
	return "";
}

static void reg_drop(struct ubx_reg **regs, size_t *num, struct ubx_name_index *ix, const ubx_module_t *owner)
{
	size_t i = *num;

	while (i-- > 0)
		if ((*regs)[i].owner == owner) {
			ubx__name_index_remove(ix, (*regs)[i].name);
			ubx__array_remove(regs, num, sizeof(**regs), i);
		}
}

void ubx__registry_drop(ubx_node_t *nd, const ubx_module_t *owner)
{
	reg_drop(&nd->protos, &nd->num_protos, &nd->proto_index, owner);
	reg_drop(&nd->types, &nd->num_types, &nd->type_index, owner);
}
