-- A minimal test harness for the Lua tests: named cases, equality checks
-- with readable messages, a non-zero exit when anything failed.
local M = { failed = 0, passed = 0 }

local here = arg[0]:match("^(.*)/[^/]*$") or "."
if here:sub(1, 1) ~= "/" then
	local h = io.popen("pwd")
	here = h:read("*l") .. "/" .. here
	h:close()
end
M.lua_dir = here .. "/.."
M.fixtures = here .. "/fixtures"
package.path = M.lua_dir .. "/?.lua;" .. package.path

local function show(v)
	if type(v) == "string" then return string.format("%q", v) end
	return tostring(v)
end

-- Runs fn as test `name`; an error inside counts as a failure.
function M.case(name, fn)
	local ok, err = pcall(fn)
	if ok then
		M.passed = M.passed + 1
	else
		M.failed = M.failed + 1
		print("FAIL " .. name .. ": " .. tostring(err))
	end
end

function M.eq(got, want, what)
	if got ~= want then
		error((what and (what .. ": ") or "") .. "expected " .. show(want) .. ", got " .. show(got), 2)
	end
end

function M.truthy(v, what)
	if not v then error((what or "value") .. " expected to be true", 2) end
end

-- Writes files { ["path"] = "text" } below a fresh temporary directory;
-- returns the directory.
function M.tree(files)
	local dir = os.tmpname()
	os.remove(dir)
	os.execute("mkdir -p '" .. dir .. "'")
	for path, text in pairs(files) do
		local sub = (dir .. "/" .. path):match("^(.*)/[^/]*$")
		os.execute("mkdir -p '" .. sub .. "'")
		local f = assert(io.open(dir .. "/" .. path, "wb"))
		f:write(text)
		f:close()
	end
	return dir
end

function M.rmtree(dir)
	os.execute("rm -rf '" .. dir .. "'")
end

function M.finish()
	print(string.format("%d passed, %d failed", M.passed, M.failed))
	os.exit(M.failed == 0 and 0 or 1)
end

return M
