-- Trigger chains of a flat model (rules section 9, "Trigger chains"): what
-- steps what. Trigger cycles (an error: the runtime would recurse for
-- ever), chains that step a block twice in one cycle, entries with
-- num_steps = 0, and cblocks that no chain reached from the system's roots
-- steps (warnings). Called by blockdiagram.check with its context.
local json_write = require("blockdiagram.json_write")
local sorted_keys = require("utils").sorted_keys

local M = {}

local TRIGGEE = "struct ubx_triggee"
local NONE = {}

-- The list of entries a chain value v holds (a "&N" value: node
-- configuration N's config when it is of the entry type): a list, one
-- entry written without its list, or none.
local function chain_list(flat, v)
	if type(v) == "string" and v:sub(1, 1) == "&" then
		local nc = flat.node_configurations and flat.node_configurations[v:sub(2)]
		if not (nc and nc.type == TRIGGEE) then return NONE end
		v = nc.config
	end
	if type(v) ~= "table" or v == json_write.null then return NONE end
	local kind = json_write.table_kind(v)
	if kind == "array" then return v end
	if kind == "object" and next(v) ~= nil then return { v } end
	return NONE
end

-- The entries of a chain value that name a block of the model:
-- { block, num_steps (nil: unset), index (1-based, in the list) }.
local function chain_entries(cx, v)
	local out = {}
	for i, e in ipairs(chain_list(cx.flat, v)) do
		if type(e) == "table" and type(e.b) == "string" and e.b:sub(1, 1) == "#" and cx.blocks[e.b:sub(2)] then
			out[#out + 1] = { block = e.b:sub(2), num_steps = type(e.num_steps) == "number" and e.num_steps or nil, index = i }
		end
	end
	return out
end

-- Whether entry e is stepped (num_steps -1 disables it).
local function enabled(e)
	return e.num_steps ~= -1
end

-- The catalog entry of block name's type, or nil.
local function proto_of(cx, name)
	return cx.idx.blocks[cx.blocks[name].type]
end

-- Whether stepping block name runs its chains: a trigger without ACTIVE
-- (an active trigger's thread runs them; its step hook does not).
local function passive(cx, name)
	local p = proto_of(cx, name)
	return p ~= nil and p.trigger and not p.active
end

-- The chains of every trigger block: name -> list of { key, entries }, keys
-- in byte order (the configs of the entry type, counted ones as the
-- catalog counts them).
local function collect(cx, find_config)
	local chains = {}
	for _, b in ipairs(cx.flat.blocks or {}) do
		local proto = cx.idx.blocks[b.type]
		local cfg = cx.cfgs[b.name]
		if proto and proto.trigger then
			local list = {}
			if cfg then
				local shp = cx.shapes[b.name] or cfg
				for _, k in ipairs(sorted_keys(cfg)) do
					local c = find_config(proto, k, shp)
					if c and c.type == TRIGGEE then list[#list + 1] = { key = k, entries = chain_entries(cx, cfg[k]) } end
				end
			end
			chains[b.name] = list
		end
	end
	return chains
end

-- "block 'X' (T): ", the start of a block's diagnostics.
local function head(cx, name)
	return "block '" .. name .. "' (" .. cx.blocks[name].type .. "): "
end

-- The position of config key k of block name (else the block's).
local function key_pos(cx, api, name, k)
	local p = cx.cfg_pos[name]
	return (p and p[k]) or api.position(cx.blocks[name])
end

-- "A -> B -> ... -> A" for the triggers stack[from..n], back to the first:
-- a cycle of more than 6 triggers shows its first 3 and last 2 (the text,
-- and the time to make it, stay bounded).
local function cycle_text(stack, from)
	local n, names = #stack - from + 1, {}
	local function name(i) names[#names + 1] = stack[i].name end
	if n <= 6 then
		for i = from, #stack do name(i) end
	else
		for i = from, from + 2 do name(i) end
		names[#names + 1] = "(" .. (n - 5) .. " more)"
		for i = #stack - 1, #stack do name(i) end
	end
	name(from)
	return table.concat(names, " -> ")
end

-- Depth-first over the passive triggers (flat order, edges in chain and
-- entry order, an explicit stack: nestings of any depth): every edge back
-- to a trigger still being walked closes a trigger cycle, reported at the
-- chain holding it.
local function walk(cx, api, chains)
	local depth = {} -- on the path: its index in stack; done: 0
	for _, b in ipairs(cx.flat.blocks or {}) do
		if not depth[b.name] and passive(cx, b.name) then
			local stack = { { name = b.name, c = 1, e = 0 } }
			depth[b.name] = 1
			while #stack > 0 do
				local top = stack[#stack]
				local list = chains[top.name]
				local nxt, key
				while not nxt and list[top.c] do
					top.e = top.e + 1
					local e = list[top.c].entries[top.e]
					if not e then
						top.c, top.e = top.c + 1, 0
					elseif enabled(e) and passive(cx, e.block) then
						nxt, key = e.block, list[top.c].key
					end
				end
				if not nxt then
					depth[top.name] = 0
					stack[#stack] = nil
				elseif (depth[nxt] or 0) > 0 then
					api.add(cx, "error", key_pos(cx, api, top.name, key), head(cx, top.name) .. key .. " steps '" .. nxt
						.. "': trigger cycle " .. cycle_text(stack, depth[nxt]), { block = top.name, key = key }, "trigger-cycle")
				elseif not depth[nxt] then
					stack[#stack + 1] = { name = nxt, c = 1, e = 0 }
					depth[nxt] = #stack
				end
			end
		end
	end
end

-- The blocks an enabled entry naming block y steps in one cycle: y, and
-- when y is a passive trigger, the blocks of its chain0's enabled entries
-- (one level: what a nested trig steps is checked at its own chain).
local function entry_steps(cx, chains, y)
	local out = { y }
	if passive(cx, y) then
		for _, ch in ipairs(chains[y]) do
			if ch.key == "chain0" then
				for _, e in ipairs(ch.entries) do
					if enabled(e) then out[#out + 1] = e.block end
				end
			end
		end
	end
	return out
end

-- "KEY[i]" or "KEY[i] (through 'U')", an entry of a double step.
local function step_at(k, index, via)
	return k .. "[" .. index .. "]" .. (via and (" (through '" .. via .. "')") or "")
end

-- Warns about entries with num_steps = 0 and about a block that two
-- entries of one chain step in one cycle (entry_steps).
local function check_entries(cx, api, chains)
	for _, b in ipairs(cx.flat.blocks or {}) do
		for _, ch in ipairs(chains[b.name] or NONE) do
			local k = ch.key
			for _, e in ipairs(ch.entries) do
				if e.num_steps == 0 then
					api.add(cx, "warning", key_pos(cx, api, b.name, k), head(cx, b.name) .. k .. "[" .. e.index
						.. "]: num_steps = 0 steps once, as 1 does; write 1, or -1 to disable the entry", { block = b.name, key = k },
						"chain-num-steps-zero")
				end
			end
			local first, reported = {}, {}
			for _, e in ipairs(ch.entries) do
				if enabled(e) then
					local mine = {}
					for i, y in ipairs(entry_steps(cx, chains, e.block)) do
						local via = i > 1 and e.block or nil
						if not mine[y] then
							mine[y] = true
							local f = first[y]
							if not f then
								first[y] = { index = e.index, via = via }
							elseif not reported[y] then
								reported[y] = true
								api.add(cx, "warning", key_pos(cx, api, b.name, k), head(cx, b.name) .. k .. " steps '" .. y
									.. "' twice in a cycle: " .. step_at(k, f.index, f.via) .. " and " .. step_at(k, e.index, via),
									{ block = b.name, key = k }, "chain-steps-twice")
							end
						end
					end
				end
			end
		end
	end
end

-- Warns about every cblock that no chain reached from the roots steps:
-- the active blocks when there are any (a deployable system), else the
-- triggers at the top level (a composable one). A reached passive
-- trigger's chains are followed, all of them (any may be switched to).
local function check_reached(cx, api, chains)
	local roots, deployable = {}, false
	for _, b in ipairs(cx.flat.blocks or {}) do
		local p = cx.idx.blocks[b.type]
		if p and p.active then
			if not deployable then roots, deployable = {}, true end
			roots[#roots + 1] = b.name
		elseif not deployable and p and p.trigger and b.from == "" then
			roots[#roots + 1] = b.name
		end
	end
	local reached, queue = {}, {}
	for _, r in ipairs(roots) do
		reached[r] = true
		queue[#queue + 1] = r
	end
	local qi = 1
	while queue[qi] do
		for _, ch in ipairs(chains[queue[qi]] or NONE) do
			for _, e in ipairs(ch.entries) do
				if enabled(e) and not reached[e.block] then
					reached[e.block] = true
					if passive(cx, e.block) then queue[#queue + 1] = e.block end
				end
			end
		end
		qi = qi + 1
	end
	local from = deployable and "an active block" or "a top-level trigger"
	for _, b in ipairs(cx.flat.blocks or {}) do
		local p = cx.idx.blocks[b.type]
		if p and p.kind == "cblock" and not reached[b.name] then
			api.add(cx, "warning", api.position(b), "block '" .. b.name .. "' (" .. b.type
				.. ") is stepped by no trigger: no chain reached from " .. from .. " steps it", { block = b.name }, "unstepped-block")
		end
	end
end

-- The trigger chain checks of the model in context cx (blockdiagram.check).
-- api: { add(cx, level, pos, msg, subject, code), position(element),
-- find_config(proto, key, cfg) }.
function M.check(cx, api)
	local chains = collect(cx, api.find_config)
	walk(cx, api, chains)
	check_entries(cx, api, chains)
	check_reached(cx, api, chains)
end

return M
