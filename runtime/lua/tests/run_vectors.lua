-- Runs every conformance vector (shared-schema/vectors/NAME/) through
-- usc-flatten.lua, with the vector directory as working directory, and
-- compares the flat model or every error line (in the order printed), the
-- sorted warnings (docs/composition-rules.md section 11), and the subjects
-- of these diagnostics (expected-subjects.txt). A vector without
-- expected.json or expected-error.txt, or with both, fails. --update
-- rewrites the expected files instead (for a new rule only: expected files
-- are reasoned from the rule book, and the diff is reviewed line by line).
--   luajit run_vectors.lua [--update] [VECTORS_DIR] [NAME...]
local here = arg[0]:match("^(.*)/[^/]*$") or "."
local function abs(p)
	if p:sub(1, 1) == "/" then return p end
	local h = io.popen("pwd")
	local cwd = h:read("*l")
	h:close()
	return cwd .. "/" .. p
end
local lua_dir = abs(here .. "/..")
local repo = lua_dir .. "/../.."
local update = false
local dir = repo .. "/shared-schema/vectors"
local only = {}
for _, a in ipairs(arg) do
	if a == "--update" then update = true
	elseif a:find("/") then dir = abs(a)
	else only[a] = true end
end
local luajit = os.getenv("LUAJIT") or "luajit"

local function read(p)
	local f = io.open(p, "rb")
	if not f then return nil end
	local s = f:read("*a")
	f:close()
	return s
end

local function write(p, s)
	local f = assert(io.open(p, "wb"))
	f:write(s)
	f:close()
end

local function q(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

local function catalog_for(vdir)
	local c = read(vdir .. "/catalog")
	if c then return vdir .. "/" .. c:match("^%s*(.-)%s*$") end
	local real = repo .. "/examples/catalog.json"
	if read(real) then return real end
	return lua_dir .. "/tests/fixtures/catalog.json"
end

local names = {}
local h = io.popen("cd " .. q(dir) .. " && ls -d */ | tr -d /")
for n in h:lines() do
	if next(only) == nil or only[n] then names[#names + 1] = n end
end
h:close()

local failures, count = 0, 0
for _, name in ipairs(names) do
	local vdir = dir .. "/" .. name
	local args = read(vdir .. "/args")
	args = args and args:match("^%s*(.-)%s*$") or "system.usc"
	-- flags: ubx-launch's -werror and -check LIST, as usc-flatten takes them
	local flags = read(vdir .. "/flags")
	flags = flags and (" " .. flags:match("^[^\n]*"):gsub("%-werror", "--werror"):gsub("%-check", "--check")) or ""
	local out, err, subj = os.tmpname(), os.tmpname(), os.tmpname()
	local cmd = "cd " .. q(vdir) .. " && env -u UBX_PLUGIN_PATH -u UBX_USC_PATH " .. luajit .. " "
		.. q(lua_dir .. "/usc-flatten.lua") .. " --catalog " .. q(catalog_for(vdir)) .. " --subjects " .. q(subj) .. flags .. " " .. q(args)
		.. " >" .. q(out) .. " 2>" .. q(err) .. "; echo $? >" .. q(out .. ".rc")
	os.execute(cmd)
	local stdout, stderr, subjects = read(out), read(err), read(subj) or ""
	local rc = tonumber(read(out .. ".rc"))
	os.remove(out)
	os.remove(err)
	os.remove(subj)
	os.remove(out .. ".rc")
	local errors, warnings = {}, {}
	for line in stderr:gmatch("[^\n]+") do
		if line:find(": warning: ", 1, true) or line:find("^warning: ") then
			warnings[#warnings + 1] = line
		else
			errors[#errors + 1] = line
		end
	end
	table.sort(warnings)
	local wtext = #warnings > 0 and (table.concat(warnings, "\n") .. "\n") or nil
	-- the subject of each diagnostic compared (the first error, the sorted
	-- warnings): "TEXT<tab>SUBJECT" lines, kept when one names something
	local subject_of = {}
	for line in subjects:gmatch("[^\n]+") do
		local text, s = line:match("^(.*)\t([^\t]*)$")
		if text and subject_of[text] == nil then subject_of[text] = s end
	end
	local etext = #errors > 0 and (table.concat(errors, "\n") .. "\n") or nil
	local stext, named, shown = {}, false, {}
	for _, e in ipairs(errors) do shown[#shown + 1] = e end
	for _, w in ipairs(warnings) do shown[#shown + 1] = w end
	for _, t in ipairs(shown) do
		local s = subject_of[t] or "{}"
		if s ~= "{}" then named = true end
		stext[#stext + 1] = t .. "\t" .. s .. "\n"
	end
	stext = named and table.concat(stext) or nil
	count = count + 1
	if update then
		os.remove(vdir .. "/expected.json")
		os.remove(vdir .. "/expected-error.txt")
		os.remove(vdir .. "/expected-warnings.txt")
		os.remove(vdir .. "/expected-subjects.txt")
		if etext then write(vdir .. "/expected-error.txt", etext)
		else write(vdir .. "/expected.json", stdout) end
		if wtext then write(vdir .. "/expected-warnings.txt", wtext) end
		if stext then write(vdir .. "/expected-subjects.txt", stext) end
		print("updated " .. name .. (#errors > 0 and (": " .. errors[1]) or ""))
	else
		local problems = {}
		local exp_err = read(vdir .. "/expected-error.txt")
		local exp = read(vdir .. "/expected.json")
		if (exp == nil) == (exp_err == nil) then
			problems[#problems + 1] = exp and "both expected.json and expected-error.txt" or "no expected.json or expected-error.txt"
		elseif rc ~= (exp_err and 1 or 0) then
			problems[#problems + 1] = "exit status " .. tostring(rc) .. ", expected " .. (exp_err and 1 or 0)
		end
		if exp_err then
			if etext ~= exp_err then
				problems[#problems + 1] = "errors differ\n  expected: " .. exp_err .. "  got:      " .. tostring(etext)
			end
		elseif exp then
			if #errors > 0 then problems[#problems + 1] = "unexpected error: " .. errors[1]
			elseif stdout ~= exp then problems[#problems + 1] = "flat model differs:\n  expected: " .. exp .. "  got:      " .. stdout end
		end
		if wtext ~= read(vdir .. "/expected-warnings.txt") then
			problems[#problems + 1] = "warnings differ:\n  expected: " .. tostring(read(vdir .. "/expected-warnings.txt"))
				.. "\n  got:      " .. tostring(wtext)
		end
		if stext ~= read(vdir .. "/expected-subjects.txt") then
			problems[#problems + 1] = "subjects differ:\n  expected: " .. tostring(read(vdir .. "/expected-subjects.txt"))
				.. "\n  got:      " .. tostring(stext)
		end
		if #problems > 0 then
			failures = failures + 1
			print("FAIL " .. name .. ": " .. table.concat(problems, "\n"))
		else
			print("ok   " .. name)
		end
	end
end
if count == 0 then print("no vectors found in " .. dir); os.exit(1) end
print(string.format("%d vectors, %d failed", count, failures))
os.exit(failures == 0 and 0 or 1)
