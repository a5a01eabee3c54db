/* errors.h: every error of the runtime, one X-macro table.
 *
 * Each entry is ERR(SYMBOL, "message"). The table is expanded into the
 * negative enum ubx_err (ubx.h) and into the message table behind
 * ubx_strerror() (src/error.c), so a code and its text cannot drift apart.
 * Values are stable: append new entries at the end. */
#ifndef UBX_ERRORS_H
#define UBX_ERRORS_H

#define UBX_ERROR_TABLE(ERR) \
	ERR(EINVALID_ARG, "invalid argument") \
	ERR(ENOMEM, "out of memory") \
	ERR(EEXIST, "already exists") \
	ERR(ENOENT, "not found") \
	ERR(EINVALID_STATE, "invalid state for this operation") \
	ERR(EINVALID_TYPE, "type mismatch") \
	ERR(ENOTYPE, "unknown type") \
	ERR(ENOPROTO, "unknown block type") \
	ERR(ENOBLOCK, "no such block") \
	ERR(ENOPORT, "no such port") \
	ERR(ENOCONFIG, "no such config") \
	ERR(ECONFIG_LEN, "config length out of its min/max bounds") \
	ERR(ECONFIG_CONST, "config is const and the block is active") \
	ERR(ECONFIG_UNSET, "required config is not set") \
	ERR(ECONFIG_VALUE, "invalid config value") \
	ERR(EPORT_DIR, "port has no such direction") \
	ERR(EPORT_LEN, "port array length mismatch") \
	ERR(EWRONG_KIND, "operation not supported by this kind of block") \
	ERR(EMODULE_NOTFOUND, "module not found on the module path") \
	ERR(EMODULE_LOAD, "module could not be loaded") \
	ERR(EMODULE_INIT, "module init failed") \
	ERR(EBLOCK_INIT, "block init hook failed") \
	ERR(EBLOCK_START, "block start hook failed") \
	ERR(EBUSY, "still in use") \
	ERR(ESYSTEM, "system call failed") \
	ERR(EOVERFLOW, "value does not fit")

#endif
