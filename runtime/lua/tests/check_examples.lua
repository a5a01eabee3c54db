-- The composition examples flatten and pass bd.check without any error or
-- warning, alone (composable: no active block) and with deploy.usc; and
-- the computed schedule comes out in data-flow order.
local t = dofile((arg[0]:match("^(.*)/[^/]*$") or ".") .. "/harness.lua")
local bd = require("blockdiagram")

local dir = t.lua_dir .. "/../../examples/composition"
local catalog = assert(bd.read_catalog(t.fixtures .. "/catalog.json"))
local EXAMPLES = { "rndchain", "deep_composition", "removal", "computed_schedule" }

local function clean(files)
	local flat, diags = bd.flatten(files)
	if flat then
		for _, d in ipairs(bd.check(flat, catalog)) do diags[#diags + 1] = d end
	end
	for _, d in ipairs(diags) do error(d.text, 0) end
	return flat
end

for _, name in ipairs(EXAMPLES) do
	t.case(name .. " is composable and clean", function()
		local flat = clean({ dir .. "/" .. name .. ".usc" })
		for _, b in ipairs(flat.blocks) do t.truthy(b.type ~= "ubx/ptrig", "no ptrig in " .. name) end
	end)
	t.case(name .. " with deploy.usc", function()
		local flat = clean({ dir .. "/" .. name .. ".usc", dir .. "/deploy.usc" })
		local found
		for _, c in ipairs(flat.configurations) do
			if c.name == "ptrig" then found = c end
		end
		t.eq(found.config.chain0[1].b, "#trig")
		t.eq(found.config.sched_policy, "SCHED_OTHER")
	end)
end

t.case("computed schedule order", function()
	local flat = clean({ dir .. "/computed_schedule.usc" })
	local chains = {}
	for _, c in ipairs(flat.configurations) do
		if c.config.chain0 then
			local names = {}
			for i, e in ipairs(c.config.chain0) do names[i] = e.b end
			chains[c.name] = table.concat(names, ",")
		end
	end
	t.eq(chains.trig, "#ramp,#first/trig,#second/trig")
	t.eq(chains["first/trig"], "#first/g,#first/f")
end)

t.case("removal drops the block, its connections and chain entry", function()
	local json = bd.to_json(clean({ dir .. "/removal.usc" }))
	t.eq(json:find("debug", 1, true), nil)
	t.eq(json:find('"mul"', 1, true), nil)
end)

t.finish()
