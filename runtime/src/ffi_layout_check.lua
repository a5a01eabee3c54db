-- ffi_layout_check.lua: ffi.cdef must accept ubx_cdef.h, and LuaJIT's
-- layout of every public struct must be C's (as ffi_layout prints it).
-- usage: luajit ffi_layout_check.lua ubx_cdef.h path/to/ffi_layout
local ffi = require("ffi")
local cdef_path, layout_prog = arg[1], arg[2]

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
if checked == 0 then
  io.stderr:write("no layout lines read from " .. layout_prog .. "\n")
  os.exit(1)
end
os.exit(failures == 0 and 0 or 1)
