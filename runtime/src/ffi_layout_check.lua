-- ffi_layout_check.lua: ffi.cdef must accept ubx_cdef.h, and LuaJIT's
-- layout of every public struct must be C's (as ffi_layout prints it).
-- With a third argument, also calls into that libubx.so through the FFI.
-- usage: luajit ffi_layout_check.lua ubx_cdef.h path/to/ffi_layout [libubx.so]
local ffi = require("ffi")
local cdef_path, layout_prog, libubx = arg[1], arg[2], arg[3]

local f = assert(io.open(cdef_path, "r"))
ffi.cdef(f:read("*a"))
f:close()

local failures, checked = 0, 0
local function expect(what, got, want)
  checked = checked + 1
  if got ~= want then
    io.stderr:write(string.format("%s: LuaJIT says %s, C says %s\n", what, tostring(got), tostring(want)))
    failures = failures + 1
  end
end

local p = assert(io.popen(layout_prog))
for line in p:lines() do
  local kind, rest = line:match("^(%S+) (.*)$")
  if kind == "size" then
    local t, n = rest:match("^(.-) (%d+)$")
    expect("sizeof(" .. t .. ")", ffi.sizeof(t), tonumber(n))
  elseif kind == "offset" then
    local t, field, n = rest:match("^(.-) (%S+) (%d+)$")
    expect("offsetof(" .. t .. ", " .. field .. ")", ffi.offsetof(t, field), tonumber(n))
  elseif kind == "const" then
    local name, n = rest:match("^(%S+) (%-?%d+)$")
    expect(name, tonumber(ffi.C[name]), tonumber(n))
  else
    error("unexpected line from " .. layout_prog .. ": " .. line)
  end
end
assert(p:close())
-- Real calls through the bound declarations: a node, a module, reflection
-- and the catalog string (freed with the C library's free).
if libubx then
  ffi.cdef("void free(void *);")
  local ubx = ffi.load(libubx)
  local err = ffi.new("int[1]")
  local nd = ubx.ubx_node_create("ffi-check", err)
  expect("ubx_node_create error", err[0], 0)
  expect("ubx_module_load(stdtypes)", ubx.ubx_module_load(nd, "stdtypes"), 0)
  local t = ubx.ubx_type_get(nd, "struct ubx_tstat")
  expect("struct ubx_tstat size", tonumber(t.size), ffi.sizeof("struct ubx_tstat"))
  expect("ubx_module_load(nope)", ubx.ubx_module_load(nd, "nope"), ffi.C.UBX_EMODULE_NOTFOUND)
  expect("last error names the module",
    ffi.string(ubx.ubx_node_last_error(nd)):find("module 'nope'", 1, true) ~= nil, true)
  local json = ubx.ubx_node_catalog_json(nd)
  expect("catalog starts", ffi.string(json):sub(1, 14), '{\n  "version":')
  ffi.C.free(json)
  ubx.ubx_log(nd, ffi.C.UBX_LOGLEVEL_ERR, "lua", "from %s %d", "lua", ffi.new("int", 7))
  local got
  ubx.ubx_log_drain(nd, function(_, _, src, msg)
    if ffi.string(src) == "lua" then got = ffi.string(msg) end
  end, nil)
  expect("log through the FFI", got, "from lua 7")
  ubx.ubx_node_destroy(nd)
end

if checked == 0 then
  io.stderr:write("no layout lines read from " .. layout_prog .. "\n")
  os.exit(1)
end
os.exit(failures == 0 and 0 or 1)
