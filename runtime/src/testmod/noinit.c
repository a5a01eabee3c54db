/* noinit.c: module noinit, a shared object without ubx_module_init. */
#include <ubx/block.h>

UBX_MODULE_EXPORT int noinit_marker(void);

UBX_MODULE_EXPORT int noinit_marker(void)
{
	return 1;
}
