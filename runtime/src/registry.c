/* registry.c: what the type and prototype registries share: every entry
 * remembers the module that registered it, so that a module's failure or
 * unloading removes exactly its own entries. */
#include "internal.h"

int ubx__reg_add(ubx_node_t *nd, struct ubx_reg **regs, size_t *num, const void *item)
{
	struct ubx_reg reg = { item, nd->loading };

	return ubx__array_push(regs, num, sizeof(reg), &reg);
}

const char *ubx__reg_module(const struct ubx_reg *regs, size_t num, const void *item)
{
	size_t i;

	for (i = 0; i < num; i++)
		if (regs[i].item == item)
			return regs[i].owner ? regs[i].owner->name : "";
	return "";
}

static void reg_drop(struct ubx_reg **regs, size_t *num, const ubx_module_t *owner)
{
	size_t i = *num;

	while (i-- > 0)
		if ((*regs)[i].owner == owner)
			ubx__array_remove(regs, num, sizeof(**regs), i);
}

void ubx__registry_drop(ubx_node_t *nd, const ubx_module_t *owner)
{
	reg_drop(&nd->protos, &nd->num_protos, owner);
	reg_drop(&nd->types, &nd->num_types, owner);
}
