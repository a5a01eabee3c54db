-- Helpers usc files may require("utils") for (microblx compatible names):
-- deepcopy and a few small table and string functions.
local M = {}

-- A deep copy of v: tables are copied recursively, shared and cyclic
-- references stay shared in the copy, metatables are kept (so a copied
-- bd.system is still a system). Never fails.
function M.deepcopy(v, seen)
	if type(v) ~= "table" then return v end
	seen = seen or {}
	if seen[v] then return seen[v] end
	local copy = {}
	seen[v] = copy
	for k, x in pairs(v) do
		copy[M.deepcopy(k, seen)] = M.deepcopy(x, seen)
	end
	return setmetatable(copy, getmetatable(v))
end

-- f with its results remembered for string and number arguments (f must
-- be a pure function of one argument); at most `bound` of them (default
-- 8192), then it starts afresh. Other arguments are passed through.
function M.memoize(f, bound)
	bound = bound or 8192
	local known, n = {}, 0
	return function(x)
		local tx = type(x)
		if (tx ~= "string" and tx ~= "number") or x ~= x then return f(x) end
		local v = known[x]
		if v == nil then
			if n >= bound then known, n = {}, 0 end
			v = f(x)
			known[x], n = v, n + 1
		end
		return v
	end
end

-- The keys of t, sorted (all of one comparable type: strings or numbers).
function M.sorted_keys(t)
	local keys, n = {}, 0
	for k in pairs(t) do n = n + 1; keys[n] = k end
	if n > 1 then table.sort(keys) end
	return keys
end

-- A shallow copy of a with every key of b set over it.
function M.table_merge(a, b)
	local r = {}
	for k, v in pairs(a) do r[k] = v end
	for k, v in pairs(b or {}) do r[k] = v end
	return r
end

-- { f(v1, k1), f(v2, k2), ... } over the list part (ipairs) of t.
function M.map(f, t)
	local r = {}
	for i, v in ipairs(t) do r[i] = f(v, i) end
	return r
end

-- The elements of the list t for which f(v) is true, in order.
function M.filter(f, t)
	local r = {}
	for _, v in ipairs(t) do
		if f(v) then r[#r + 1] = v end
	end
	return r
end

-- f(v1, f(v2, ... f(vn, init))): a right fold over the list t.
function M.foldr(f, init, t)
	local acc = init
	for i = #t, 1, -1 do acc = f(t[i], acc) end
	return acc
end

-- The pieces of s between occurrences of the plain separator sep.
function M.split(s, sep)
	local r, start = {}, 1
	while true do
		local i, j = s:find(sep, start, true)
		if not i then
			r[#r + 1] = s:sub(start)
			return r
		end
		r[#r + 1] = s:sub(start, i - 1)
		start = j + 1
	end
end

-- s without leading and trailing white space.
function M.strip(s)
	return (s:gsub("^%s+", ""):gsub("%s+$", ""))
end

-- A readable, deterministic (sorted keys) Lua-like rendering of v.
function M.tab2str(v)
	if type(v) == "string" then return string.format("%q", v) end
	if type(v) ~= "table" then return tostring(v) end
	local keys = {}
	for k in pairs(v) do keys[#keys + 1] = k end
	table.sort(keys, function(a, b)
		if type(a) == type(b) and (type(a) == "number" or type(a) == "string") then return a < b end
		return type(a) < type(b)
	end)
	local parts = {}
	for _, k in ipairs(keys) do
		local ks = type(k) == "string" and k:match("^[%a_][%w_]*$") and k or ("[" .. M.tab2str(k) .. "]")
		parts[#parts + 1] = ks .. "=" .. M.tab2str(v[k])
	end
	return "{" .. table.concat(parts, ", ") .. "}"
end

return M
