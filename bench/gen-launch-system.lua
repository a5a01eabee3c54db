-- gen-launch-system.lua: writes a composition of about N blocks nested DEPTH
-- levels deep for the launch benchmark (bench/cases/launch-time.sh).
--   luajit gen-launch-system.lua N DEPTH DIR   -> DIR/level1.usc ... levelDEPTH.usc
-- Level l mounts FAN copies of level l+1 (the same file, loaded several
-- times), holds K ubx/math_double blocks chained y -> x, and connects its
-- last block to the first block of every child, so there are about as many
-- connections as blocks. FAN is the largest that leaves K >= 4; prints the
-- real block and connection counts.
local n, depth, dir = tonumber(arg[1]), tonumber(arg[2]), arg[3]
assert(n and depth and dir, "usage: gen-launch-system.lua N DEPTH DIR")

local function systems(fan)
  local s, w = 0, 1
  for _ = 1, depth do s, w = s + w, w * fan end
  return s
end

local fan = 1
while systems(fan + 1) * 4 <= n do fan = fan + 1 end
local nsys = systems(fan)
local k = math.max(1, math.floor(n / nsys + 0.5))

for level = 1, depth do
  local out = {}
  local function w(s) out[#out + 1] = s end
  w('local bd = require("blockdiagram")\n')
  w("return bd.system {\n")
  w('  imports = { "stdtypes", "lfds_cyclic", "math_double" },\n')
  if level < depth then
    w("  subsystems = {\n")
    for c = 0, fan - 1 do w(string.format('    c%d = bd.load("level%d.usc"),\n', c, level + 1)) end
    w("  },\n")
  end
  w("  blocks = {\n")
  for i = 0, k - 1 do w(string.format('    { name = "b%d", type = "ubx/math_double" },\n', i)) end
  w("  },\n  configurations = {\n")
  for i = 0, k - 1 do w(string.format('    { name = "b%d", config = { func = "sin" } },\n', i)) end
  w("  },\n  connections = {\n")
  for i = 0, k - 2 do w(string.format('    { src = "b%d.y", tgt = "b%d.x" },\n', i, i + 1)) end
  if level < depth then
    for c = 0, fan - 1 do w(string.format('    { src = "b%d.y", tgt = "c%d/b0.x" },\n', k - 1, c)) end
  end
  w("  },\n}\n")
  local f = assert(io.open(string.format("%s/level%d.usc", dir, level), "w"))
  f:write(table.concat(out))
  f:close()
end

local blocks = nsys * k
local children = nsys - 1
print(string.format("%d %d", blocks, nsys * (k - 1) + children))
