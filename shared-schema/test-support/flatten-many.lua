-- Test support for src/mutants.test.ts: runs the runtime's bd.flatten and
-- bd.check (as usc-flatten.lua does) on many models in one luajit process.
--   luajit flatten-many.lua RUNTIME_LUA_DIR CATALOG LIST
-- LIST holds one model a line: the root file paths, comma-separated. For
-- each it prints "OK" and the canonical JSON, or "ERR" and the first error
-- line, then a line "--end--".
local lua_dir, catalog_path, list = arg[1], arg[2], arg[3]
package.path = lua_dir .. "/?.lua;" .. package.path
local bd = require("blockdiagram")
local catalog = assert(bd.read_catalog(catalog_path))

for line in io.lines(list) do
	local files = {}
	for f in line:gmatch("[^,]+") do files[#files + 1] = f end
	local ok, flat, diags = pcall(bd.flatten, files, { catalog = catalog })
	if not ok then
		io.write("ERR\ninternal error: ", tostring(flat), "\n")
	else
		if flat then
			for _, d in ipairs(bd.check(flat, catalog, {})) do diags[#diags + 1] = d end
		end
		local first
		for _, d in ipairs(diags) do
			if d.level == "error" then first = first or d.text end
		end
		if flat and not first then
			io.write("OK\n", bd.to_json(flat))
		else
			io.write("ERR\n", tostring(first), "\n")
		end
	end
	io.write("--end--\n")
end
