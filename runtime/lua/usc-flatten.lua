-- usc-flatten: prints the canonical flat model of usc files, or their
-- diagnostics (errors first, then warnings) and exits 1 on error.
-- --subjects FILE also writes each diagnostic's subject there, one line
-- each in the order printed: its text, a tab, the subject as canonical JSON
-- (the conformance harness compares them).
--   luajit usc-flatten.lua [--catalog FILE] [--werror] [--check LIST] [--plugin-path DIR]... [--subjects FILE] FILE[,FILE...]
-- (--check: bd.check's checks, as ubx-launch -check takes them)
local here = (arg and arg[0] or ""):match("^(.*)/[^/]*$") or "."
package.path = here .. "/?.lua;" .. package.path

local bd = require("blockdiagram")

local function usage()
	io.stderr:write("usage: luajit usc-flatten.lua [--catalog FILE] [--werror] [--check LIST] [--plugin-path DIR]... [--subjects FILE] FILE[,FILE...]\n")
	os.exit(2)
end

local files, opts, catalog_path, subjects_path = {}, { plugin_path = {}, checks = {} }, nil, nil
local i = 1
while i <= #arg do
	local a = arg[i]
	if a == "--catalog" then i = i + 1; catalog_path = arg[i] or usage()
	elseif a == "--werror" then opts.werror = true
	elseif a == "--subjects" then i = i + 1; subjects_path = arg[i] or usage()
	elseif a == "--check" then
		i = i + 1
		for c in (arg[i] or usage()):gmatch("[^,]+") do opts.checks[c] = true end
	elseif a == "--plugin-path" then i = i + 1; opts.plugin_path[#opts.plugin_path + 1] = arg[i] or usage()
	elseif a:sub(1, 2) == "--" then usage()
	else
		for f in a:gmatch("[^,]+") do files[#files + 1] = f end
	end
	i = i + 1
end
if #files == 0 then usage() end

if catalog_path then
	local cat, err = bd.read_catalog(catalog_path)
	if not cat then
		io.stderr:write("usc-flatten: ", require("blockdiagram.diag").printable(err), "\n")
		os.exit(1)
	end
	opts.catalog = cat
end

local flat, diags = bd.flatten(files, opts)
if flat and opts.catalog then
	for _, d in ipairs(bd.check(flat, opts.catalog, opts)) do diags[#diags + 1] = d end
end
local failed = not flat or bd.has_errors(diags)
local subjects = subjects_path and assert(io.open(subjects_path, "wb"))
local encode = require("blockdiagram.json_write").encode
for _, level in ipairs({ "error", "warning" }) do
	for _, d in ipairs(diags) do
		-- control bytes escaped, as ubx-launch prints them (docs/launcher.md)
		if d.level == level then
			io.stderr:write(require("blockdiagram.diag").printable(d.text), "\n")
			if subjects then subjects:write(d.text, "\t", encode(d.subject or {}), "\n") end
		end
	end
end
if subjects then subjects:close() end
if failed then os.exit(1) end
io.stdout:write(bd.to_json(flat))
