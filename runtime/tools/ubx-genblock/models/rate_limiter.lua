-- A block model in microblx's genblock syntax (block { ... } with
-- configurations and ports as microblx's models write them), one of the
-- two specifications runtime/packaging/test/test_genblock.sh builds:
--   ubx-genblock -m rate_limiter.lua -d rate_limiter
return block {
  name = "rate_limiter",
  meta_data = "limits how fast a vector signal may change",
  port_cache = true,

  configurations = {
    { name = "max_rate", type_name = "double", len = 4, doc = "largest change per second, per element" },
    { name = "dims", type_name = "uint32_t", doc = "elements in use" },
    { name = "label", type_name = "char", doc = "a name for the log" },
  },

  ports = {
    { name = "in", in_type_name = "double", in_data_len = 4, doc = "the signal" },
    { name = "out", out_type_name = "double", out_data_len = 4, doc = "the limited signal" },
    { name = "count", out_type_name = "unsigned long", doc = "steps so far" },
    { name = "reset", in_type_name = "int8_t", doc = "1: start over" },
  },

  operations = { start = true, stop = true, step = true },
}
