-- test_init_constraints.lua: the core's init check of declared config
-- constraints (runtime/src/constraint.c) says what bd.check says. Every
-- conformance vector named constraint-* with an expected error
-- ("FILE:LINE: block 'X' (T): config 'K': PROBLEM") is flattened, then
-- instantiated and initialised with no bd.check in front (ubx/system.lua,
-- as test_instantiate.lua): init must fail for block X with
-- "config 'K': PROBLEM", the same text. Run by CTest with plain luajit:
-- UBX_CDEF, UBX_LIB, UBX_MODULES set, runtime/lua as argument 1 and the
-- vectors directory as argument 2.
package.path = arg[1] .. "/?.lua;" .. arg[1] .. "/?/init.lua;" .. package.path

local bd = require("blockdiagram")
local core = require("ubx.core")
local system = require("ubx.system")
local C = core.C

local vectors = arg[2]
local failures, count = 0, 0

local function fail(what)
  failures = failures + 1
  io.stderr:write("FAIL: " .. what .. "\n")
end

local function read(path)
  local f = io.open(path, "r")
  if not f then return nil end
  local s = f:read("*l")
  f:close()
  return s
end

-- The init error of the flat model (nil when everything initialises).
local function init_error(flat)
  local nd = assert(core.node_create("test_init_constraints"))
  local sys = system.new(nd, flat, {
    locate = function() return "L" end,
    null = bd.null,
  })
  local ok, err = pcall(function()
    for _, p in ipairs({ "import", "create", "configure", "connect", "init" }) do system[p](sys) end
  end)
  C.ubx_node_destroy(nd)
  if ok then return nil end
  local user, msg = system.is_error(err)
  if not user then error(err, 0) end
  return msg
end

local ls = assert(io.popen("ls '" .. vectors .. "'"))
for name in ls:lines() do
  local dir = vectors .. "/" .. name
  -- (a vector with a catalog of its own has block types no module here has)
  local want = name:match("^constraint%-") and not read(dir .. "/catalog") and read(dir .. "/expected-error.txt")
  if want then
    count = count + 1
    local problem = want:match("^[^:]+:%d+: [^']*'[^']*'.-: (config '.*)$")
    local flat, diags = bd.flatten({ dir .. "/" .. (read(dir .. "/args") or "system.usc") })
    if not problem then
      fail(name .. ": expected error is not a config problem: " .. want)
    elseif not flat then
      fail(name .. ": does not flatten: " .. tostring(diags and diags[1] and diags[1].msg))
    else
      local got = init_error(flat)
      local expect = ": init failed: " .. problem
      -- a block's on_config refusing the value when it is set says it too
      local on_set = ": refused by the block: " .. problem
      if not got or (got:sub(-#expect) ~= expect and got:sub(-#on_set) ~= on_set) then
        fail(name .. ":\n  init said: " .. tostring(got) .. "\n  expected:  ..." .. expect)
      end
    end
  end
end
ls:close()

if count == 0 then fail("no constraint-* vectors under " .. vectors) end
if failures > 0 then
  io.stderr:write(failures .. " of " .. count .. " constraint vectors: init says otherwise\n")
  os.exit(1)
end
print("init constraints: " .. count .. " vectors say the same")
