-- Unit tests of utils.lua (the helpers usc files may require).
local t = dofile((arg[0]:match("^(.*)/[^/]*$") or ".") .. "/harness.lua")
local utils = require("utils")

t.case("deepcopy copies recursively and keeps metatables", function()
	local mt = {}
	local inner = { 1, 2 }
	local v = setmetatable({ a = inner, b = inner, s = "x" }, mt)
	v.self = v
	local c = utils.deepcopy(v)
	t.truthy(c ~= v and c.a ~= inner, "new tables")
	t.eq(getmetatable(c), mt, "metatable")
	t.eq(c.a, c.b, "shared stays shared")
	t.eq(c.self, c, "cycle")
	c.a[1] = 9
	t.eq(inner[1], 1, "original untouched")
	t.eq(utils.deepcopy(5), 5)
end)

t.case("table_merge, map, filter, foldr", function()
	local m = utils.table_merge({ a = 1, b = 2 }, { b = 3 })
	t.eq(m.a, 1)
	t.eq(m.b, 3)
	t.eq(table.concat(utils.map(function(v) return v * 2 end, { 1, 2, 3 }), ","), "2,4,6")
	t.eq(table.concat(utils.filter(function(v) return v % 2 == 1 end, { 1, 2, 3 }), ","), "1,3")
	t.eq(utils.foldr(function(v, acc) return acc .. v end, "", { "a", "b" }), "ba")
end)

t.case("split, strip, tab2str", function()
	t.eq(table.concat(utils.split("a,b,,c", ","), "|"), "a|b||c")
	t.eq(table.concat(utils.split("a.b", "."), "|"), "a|b")
	t.eq(utils.strip("  x y \n"), "x y")
	t.eq(utils.tab2str({ b = 1, a = { 2 } }), "{a={[1]=2}, b=1}")
end)

t.case("memoize: one call per string or number, up to the bound; other arguments pass through", function()
	local calls = 0
	local f = utils.memoize(function(x) calls = calls + 1; return x == "a" or x == 1 end, 2)
	t.eq(f("a"), true)
	t.eq(f("a"), true)
	t.eq(f(2), false)
	t.eq(f(2), false)
	t.eq(calls, 2)
	t.eq(f("b"), false) -- the bound is reached: starts afresh
	t.eq(f("a"), true)
	t.eq(calls, 4)
	t.eq(f(nil), false)
	t.eq(f(0 / 0), false)
	t.eq(f(0 / 0), false)
	t.eq(calls, 7)
end)

t.finish()
