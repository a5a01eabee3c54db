-- Computed schedules (composition.md section 5): the built-in `dataflow`
-- plugin and third-party plugins (Lua modules or executables speaking JSON
-- on stdin/stdout), rules section 4.7 and 5.
local json_read = require("blockdiagram.json_read")
local json_write = require("blockdiagram.json_write")

local sorted_keys = require("utils").sorted_keys

local M = {}

-- A binary min-heap of strings (byte order).
local function heap_push(h, v)
	local i = #h + 1
	h[i] = v
	while i > 1 do
		local p = math.floor(i / 2)
		if h[p] <= h[i] then break end
		h[p], h[i] = h[i], h[p]
		i = p
	end
end

local function heap_pop(h)
	local top, n = h[1], #h
	h[1] = h[n]
	h[n] = nil
	n = n - 1
	local i = 1
	while true do
		local l, r, m = 2 * i, 2 * i + 1, i
		if l <= n and h[l] < h[m] then m = l end
		if r <= n and h[r] < h[m] then m = r end
		if m == i then break end
		h[m], h[i] = h[i], h[m]
		i = m
	end
	return top
end

-- Orders nodes (a list of fqns) so that each comes after the nodes feeding
-- it. edges: list of { from, to } (distinct pairs of nodes). warn(from, to)
-- is called for every edge ignored to break a cycle. Returns the chain:
-- { { b = "#fqn", num_steps = 1 }, ... }. O((V + E) log V).
function M.dataflow(nodes, edges, warn)
	local succ, preds, indeg = {}, {}, {}
	for _, n in ipairs(nodes) do succ[n], preds[n], indeg[n] = {}, {}, 0 end
	for _, e in ipairs(edges) do
		local a, b = e[1], e[2]
		succ[a][#succ[a] + 1] = b
		preds[b][#preds[b] + 1] = a
		indeg[b] = indeg[b] + 1
	end
	local sorted = {}
	for i, n in ipairs(nodes) do sorted[i] = n end
	table.sort(sorted)
	local ready, taken, chain, cursor = {}, {}, {}, 1
	for _, n in ipairs(sorted) do
		if indeg[n] == 0 then heap_push(ready, n) end
	end
	local function take(n)
		taken[n] = true
		chain[#chain + 1] = { b = "#" .. n, num_steps = 1 }
		for _, s in ipairs(succ[n]) do
			indeg[s] = indeg[s] - 1
			if indeg[s] == 0 and not taken[s] then heap_push(ready, s) end
		end
	end
	while #chain < #sorted do
		if #ready > 0 then
			local n = heap_pop(ready)
			if not taken[n] then take(n) end
		else
			while taken[sorted[cursor]] do cursor = cursor + 1 end
			local n = sorted[cursor]
			local from = {}
			for _, p in ipairs(preds[n]) do
				if not taken[p] then from[#from + 1] = p end
			end
			table.sort(from)
			for _, p in ipairs(from) do warn(p, n) end
			take(n)
		end
	end
	return chain
end

-- The exit status of os.execute's result (Lua 5.1: a wait status).
local function exit_status(a, b, c)
	if type(a) == "number" then
		if a > 255 then return math.floor(a / 256) end
		return a
	end
	if b == "exit" then return c end
	return 128 + (c or 0)
end

local function shell_quote(s)
	return "'" .. s:gsub("'", "'\\''") .. "'"
end

-- Finds plugin `name` on the plugin path: returns "lua"|"exec", path; or
-- nil and the searched path (for the error message).
function M.find(name, dirs)
	for _, d in ipairs(dirs) do
		local lua = d .. "/" .. name .. ".lua"
		local f = io.open(lua, "rb")
		if f then f:close() return "lua", lua end
	end
	for _, d in ipairs(dirs) do
		local exe = d .. "/" .. name
		if exit_status(os.execute("test -f " .. shell_quote(exe) .. " -a -x " .. shell_quote(exe))) == 0 then
			return "exec", exe
		end
	end
	return nil
end

-- Checks a plugin answer: an object of chainN lists of entries
-- { b = "#fqn" (existing block), num_steps?, every? }. Returns nil or the
-- reason.
function M.check_answer(ans, block_exists)
	if type(ans) ~= "table" or ans == json_write.null or json_write.table_kind(ans) ~= "object" then
		return "expected an object of chains"
	end
	for _, k in ipairs(sorted_keys(ans)) do
		local chain = ans[k]
		if not k:match("^chain%d+$") then return "unexpected key '" .. k .. "'" end
		if type(chain) ~= "table" or chain == json_write.null or json_write.table_kind(chain) == nil
			or (next(chain) ~= nil and json_write.table_kind(chain) ~= "array") then
			return k .. ": expected a list"
		end
		for i, e in ipairs(chain) do
			local where = k .. "[" .. (i - 1) .. "]"
			if type(e) ~= "table" or json_write.table_kind(e) ~= "object" then
				return where .. ": expected an object"
			end
			for ek, ev in pairs(e) do
				if ek == "b" then
					if type(ev) ~= "string" or ev:sub(1, 1) ~= "#" then return where .. ".b: expected \"#block\"" end
					if not block_exists(ev:sub(2)) then return where .. ".b: unknown block '" .. ev:sub(2) .. "'" end
				elseif ek == "num_steps" or ek == "every" then
					if type(ev) ~= "number" then return where .. "." .. ek .. ": expected a number" end
				else
					return where .. ": unexpected key '" .. tostring(ek) .. "'"
				end
			end
			if e.b == nil then return where .. ": missing key 'b'" end
		end
	end
	return nil
end

-- Runs the third-party plugin `name` (kind, path from M.find) for request,
-- with the flat model `flat` (a Lua table). Returns the answer table, or
-- nil and the error message (naming the plugin).
function M.run(name, kind, path, request, flat, timeout)
	local pre = "schedule plugin '" .. name .. "' "
	if kind == "lua" then
		local ok, mod = pcall(dofile, path)
		if not ok then return nil, pre .. "failed: " .. tostring(mod) end
		if type(mod) ~= "table" or type(mod.schedule) ~= "function" then
			return nil, pre .. "failed: the module does not return a table with a schedule function"
		end
		local ok2, ans = pcall(mod.schedule, flat, request)
		if not ok2 then return nil, pre .. "failed: " .. tostring(ans) end
		return ans
	end
	local input = os.tmpname()
	local output = os.tmpname()
	local f = assert(io.open(input, "wb"))
	f:write(json_write.encode({ request = request, system = flat }), "\n")
	f:close()
	local cmd = "timeout -k 1 " .. timeout .. " " .. shell_quote(path) .. " <" .. shell_quote(input)
		.. " >" .. shell_quote(output) .. " 2>/dev/null"
	local status = exit_status(os.execute(cmd))
	local h = io.open(output, "rb")
	local text = h and h:read("*a") or ""
	if h then h:close() end
	os.remove(input)
	os.remove(output)
	if status == 124 then return nil, pre .. "timed out after " .. timeout .. " s" end
	if status ~= 0 then return nil, pre .. "failed (exit status " .. status .. ")" end
	local ans, err = json_read.decode(text)
	if err then return nil, pre .. "answered invalid JSON: " .. err end
	return ans
end

return M
