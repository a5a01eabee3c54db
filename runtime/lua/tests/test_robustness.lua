-- Robustness: mutants of every vector's system.usc / system.json (each
-- string literal in turn replaced by a number, a table, a reference, nil
-- or null; each table key renamed) must give diagnostics, never an
-- internal error of the flattener or the checker.
local t = dofile((arg[0]:match("^(.*)/[^/]*$") or ".") .. "/harness.lua")
local bd = require("blockdiagram")

local vectors = t.lua_dir .. "/../../shared-schema/vectors"
local catalog = assert(bd.read_catalog(t.fixtures .. "/catalog.json"))
local REPLACEMENTS = {
	usc = { "5", "{}", "{ 1, x = 2 }", '"#nope"', '"&nope"', '"a.b.c"', "nil", '""' },
	json = { "5", "{}", "[1]", "null", '"#nope"', '"&nope"', '"a.b.c"', '""', "true" },
}
-- An internal error names our sources; an error of the usc code itself
-- names the usc file (and is fine).
local INTERNAL = { "blockdiagram/", "blockdiagram.lua:", "utils.lua:", "traceback" }

local function internal(text)
	for _, s in ipairs(INTERNAL) do
		if text:find(s, 1, true) then return true end
	end
	return false
end

local h = io.popen("cd '" .. vectors .. "' && ls -d */ | tr -d /")
local names = {}
for n in h:lines() do names[#names + 1] = n end
h:close()

local mutants = 0
for _, name in ipairs(names) do
	local src = vectors .. "/" .. name
	for _, kind in ipairs({ "usc", "json" }) do
		local file = "system." .. kind
		local f = io.open(src .. "/" .. file)
		if f then
			local text = f:read("*a")
			f:close()
			-- string literals, then (usc) table keys `name =`, each mutated in turn
			local literals = {}
			for a, b in text:gmatch('()"[^"\n]*"()') do literals[#literals + 1] = { a, b } end
			if kind == "usc" then
				for a, b in text:gmatch("()[%a_][%w_]*() = ") do literals[#literals + 1] = { a, b, key = true } end
			end
			t.case(name, function()
				local dir = os.tmpname()
				os.remove(dir)
				os.execute("cp -r '" .. src .. "' '" .. dir .. "'")
				local reps = REPLACEMENTS[kind]
				for i, lit in ipairs(literals) do
					local rep = lit.key and (text:sub(lit[1], lit[2] - 1) .. "_x") or reps[(i % #reps) + 1]
					local out = assert(io.open(dir .. "/" .. file, "w"))
					out:write(text:sub(1, lit[1] - 1), rep, text:sub(lit[2]))
					out:close()
					mutants = mutants + 1
					local flat, diags = bd.flatten({ dir .. "/" .. file })
					if flat then
						local ok, cd = pcall(bd.check, flat, catalog)
						if not ok then error("bd.check raised: " .. tostring(cd) .. " for literal " .. i, 0) end
						for _, d in ipairs(cd) do diags[#diags + 1] = d end
						bd.to_json(flat)
					end
					for _, d in ipairs(diags) do
						if internal(d.text) then error("literal " .. i .. " -> " .. rep .. ": " .. d.text, 0) end
					end
				end
				os.execute("rm -rf '" .. dir .. "'")
			end)
		end
	end
end
t.truthy(mutants > 300, "mutants made")
print(mutants .. " mutants")
t.finish()
