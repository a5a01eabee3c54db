/* error.c: the messages of the error codes, expanded from the one table in
 * errors.h so that codes and texts cannot drift apart. */
#include <ubx/ubx.h>

#define UBX_ERR_MSG_ENTRY(sym, msg) msg,
static const char *const ubx_errmsgs[] = { UBX_ERROR_TABLE(UBX_ERR_MSG_ENTRY) };
#undef UBX_ERR_MSG_ENTRY

/* Never NULL: a code outside the table gets "unknown error". */
const char *ubx_strerror(int err)
{
	if (err == UBX_OK)
		return "success";
	if (err > UBX__ERR_FIRST && err < UBX__ERR_END)
		return ubx_errmsgs[err - UBX__ERR_FIRST - 1];
	return "unknown error";
}
