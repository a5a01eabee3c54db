/* ffi_layout.c: prints C's sizes and offsets of the public structs, one
 * "size TYPE N" or "offset TYPE FIELD N" per line, for the FFI test to
 * compare with what LuaJIT makes of ubx_cdef.h. */
#include <stdio.h>

#include <ubx/ubx.h>

#define SIZE(t) printf("size %s %zu\n", #t, sizeof(t))
#define OFF(t, f) printf("offset %s %s %zu\n", #t, #f, offsetof(t, f))

int main(void)
{
	SIZE(ubx_field_t);
	SIZE(ubx_type_t);
	SIZE(ubx_proto_port_t);
	SIZE(ubx_proto_config_t);
	SIZE(ubx_proto_check_t);
	SIZE(ubx_data_t);
	SIZE(ubx_proto_t);
	SIZE(ubx_port_t);
	SIZE(ubx_config_t);
	SIZE(ubx_block_t);
	SIZE(struct ubx_timespec);
	SIZE(struct ubx_tstat);
	SIZE(enum ubx_err);
	OFF(ubx_type_t, num_fields);
	OFF(ubx_proto_port_t, flags);
	OFF(ubx_proto_config_t, count_config);
	OFF(ubx_proto_config_t, checks);
	OFF(ubx_proto_check_t, max);
	OFF(ubx_proto_check_t, when_in);
	OFF(ubx_proto_t, write);
	OFF(ubx_port_t, stat_writes);
	OFF(ubx_config_t, value);
	OFF(ubx_config_t, dynamic);
	OFF(ubx_block_t, private_data);
	OFF(ubx_block_t, loglevel);
	OFF(struct ubx_tstat, sum_ns);
	printf("const UBX_EOVERFLOW %d\n", UBX_EOVERFLOW);
	printf("const UBX_STATE_ACTIVE %d\n", UBX_STATE_ACTIVE);
	return 0;
}
