-- Benchmark driver for compose-flatten.sh: generates a composition of about
-- N blocks (and about as many connections) nested DEPTH levels deep, one
-- usc file per level mounted several times, with dataflow schedules at
-- every level; flattens it RUNS times and prints the best time (ms), the
-- block and connection counts and the peak RSS (kB) as one line.
--   luajit compose-flatten.lua LUA_DIR N DEPTH RUNS
local lua_dir, n, depth, runs = arg[1], tonumber(arg[2]), tonumber(arg[3]), tonumber(arg[4])
package.path = lua_dir .. "/?.lua;" .. package.path
local bd = require("blockdiagram")

-- Systems in a tree of `depth` levels with branching b.
local function systems(b)
	local s, level = 0, 1
	for _ = 1, depth do s = s + level; level = level * b end
	return s
end

local b = 1
while systems(b + 1) <= n / 4 do b = b + 1 end
local k = math.max(1, math.floor(n / systems(b) + 0.5) - 1)

local dir = os.tmpname()
os.remove(dir)
os.execute("mkdir -p " .. dir)
for level = depth, 1, -1 do
	local lines = { "local bd = require('blockdiagram')", "local subs, conns, cfgs = {}, {}, {}" }
	lines[#lines + 1] = "local blocks = { { name = 'trig', type = 'ubx/trig' } }"
	lines[#lines + 1] = "for i = 1, " .. k .. " do"
	lines[#lines + 1] = "  blocks[#blocks + 1] = { name = 'f' .. i, type = 'ubx/math_double' }"
	lines[#lines + 1] = "  cfgs[#cfgs + 1] = { name = 'f' .. i, config = { func = 'sin', mul = i / 4 } }"
	lines[#lines + 1] = "  if i > 1 then conns[#conns + 1] = { src = 'f' .. (i - 1) .. '.y', tgt = 'f' .. i .. '.x' } end"
	lines[#lines + 1] = "end"
	if level < depth then
		lines[#lines + 1] = "for m = 1, " .. b .. " do"
		lines[#lines + 1] = "  subs['m' .. m] = bd.load('level" .. (level + 1) .. ".usc')"
		lines[#lines + 1] = "  conns[#conns + 1] = { src = 'f" .. k .. ".y', tgt = 'm' .. m .. '/f1.x' }"
		lines[#lines + 1] = "  cfgs[#cfgs + 1] = { name = 'm' .. m .. '/f1', config = { mul = 2 } }"
		lines[#lines + 1] = "end"
	end
	lines[#lines + 1] = "return bd.system { imports = { 'stdtypes', 'math_double', 'trig' }, subsystems = subs,"
	lines[#lines + 1] = "  blocks = blocks, configurations = cfgs, connections = conns,"
	lines[#lines + 1] = "  schedules = { { trig = 'trig', plugin = 'dataflow' } } }"
	local f = assert(io.open(dir .. "/level" .. level .. ".usc", "w"))
	f:write(table.concat(lines, "\n"), "\n")
	f:close()
end

local best, flat = math.huge, nil
for _ = 1, runs do
	collectgarbage("collect")
	local t0 = os.clock()
	local diags
	flat, diags = bd.flatten({ dir .. "/level1.usc" })
	local dt = os.clock() - t0
	if not flat then error(diags[#diags].text) end
	if dt < best then best = dt end
end
os.execute("rm -rf " .. dir)

local peak = 0
for line in io.lines("/proc/self/status") do
	local kb = line:match("^VmHWM:%s*(%d+)")
	if kb then peak = tonumber(kb) end
end
print(string.format("%.3f %d %d %d", best * 1000, #flat.blocks, #flat.connections, peak))
