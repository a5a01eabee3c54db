-- gen-launch-system.lua: writes a hierarchical composition of about N
-- blocks for the launch benchmark (bench/cases/launch-time.sh).
--   luajit gen-launch-system.lua N DIR   -> DIR/root.usc, DIR/a.usc, DIR/b.usc, DIR/leaf.usc
-- The shape of the issue's microblx comparison, grown by repeating it:
-- root mounts R copies of a.usc, a mounts 5 of b.usc, b mounts 5 of
-- leaf.usc (so 1,000 blocks are 5x5x5 nested subsystems). A leaf holds 8
-- ubx/math_double blocks chained y -> x (7 connections, each a
-- ubx/lfds_cyclic iblock) and a ubx/trig stepping them; every system has a
-- trig that steps its children's trigs; the root holds a node
-- configuration, used by one deep override (a block three mounts down).
-- R = N / 200 (at least 1): every size is the same systems repeated, so a
-- launch that is linear costs the same per block at 1,000 as at 10,000.
-- Prints the real counts: blocks (math_double and trig; the iblocks the
-- connections make not included), connections, systems (= trigs).
local n, dir = tonumber(arg[1]), arg[2]
assert(n and dir, "usage: gen-launch-system.lua N DIR")

local FAN, K = 5, 8
local roots = math.max(1, math.floor(n / (FAN * FAN * K) + 0.5))

local function write(name, text)
  local f = assert(io.open(dir .. "/" .. name, "w"))
  f:write(text)
  f:close()
end

-- A system mounting `fan` copies of `child` as c0.., with a trig stepping
-- theirs; `extra` goes into the system table as it is (Lua source).
local function mounting(child, fan, extra)
  local out, chain = {}, {}
  local function w(s) out[#out + 1] = s end
  w('local bd = require("blockdiagram")\n')
  w("return bd.system {\n")
  w('  imports = { "stdtypes", "trig" },\n')
  w("  subsystems = {\n")
  for c = 0, fan - 1 do
    w(string.format('    c%d = bd.load("%s"),\n', c, child))
    chain[#chain + 1] = string.format('{ b = "#c%d/trig", num_steps = 1 }', c)
  end
  w("  },\n")
  w('  blocks = { { name = "trig", type = "ubx/trig" } },\n')
  w("  configurations = {\n")
  w(string.format('    { name = "trig", config = { chain0 = { %s } } },\n', table.concat(chain, ", ")))
  w(extra or "")
  w("  },\n")
  w("}\n")
  return table.concat(out)
end

local leaf = {}
do
  local function w(s) leaf[#leaf + 1] = s end
  local chain = {}
  w('local bd = require("blockdiagram")\n')
  w("return bd.system {\n")
  w('  imports = { "stdtypes", "lfds_cyclic", "math_double", "trig" },\n')
  w("  blocks = {\n")
  for i = 0, K - 1 do
    w(string.format('    { name = "b%d", type = "ubx/math_double" },\n', i))
    chain[#chain + 1] = string.format('{ b = "#b%d", num_steps = 1 }', i)
  end
  w('    { name = "trig", type = "ubx/trig" },\n')
  w("  },\n  configurations = {\n")
  for i = 0, K - 1 do w(string.format('    { name = "b%d", config = { func = "sin", mul = %d } },\n', i, i + 1)) end
  w(string.format('    { name = "trig", config = { chain0 = { %s } } },\n', table.concat(chain, ", ")))
  w("  },\n  connections = {\n")
  for i = 0, K - 2 do w(string.format('    { src = "b%d.y", tgt = "b%d.x" },\n', i, i + 1)) end
  w("  },\n}\n")
end

write("leaf.usc", table.concat(leaf))
write("b.usc", mounting("leaf.usc", FAN))
write("a.usc", mounting("b.usc", FAN))
local root = mounting("a.usc", roots, '    { name = "c0/c0/c0/b3", config = { func = "cos", mul = "&gain" } },\n')
root = root:gsub('  blocks = ', '  node_configurations = { gain = { type = "double", config = 0.5 } },\n  blocks = ', 1)
write("root.usc", root)

local leaves = roots * FAN * FAN
local systems = 1 + roots + roots * FAN + leaves
print(string.format("%d %d %d", leaves * K + systems, leaves * (K - 1), systems))
