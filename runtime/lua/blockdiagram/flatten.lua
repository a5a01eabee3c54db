-- Flattening a tree of systems into the flat model: unnamed merge,
-- command-line merge, mounting, removal, configurations, node
-- configurations, catalog-free checks and schedules, in the order of
-- docs/composition-rules.md section 4. Everything is indexed by name, so
-- the work grows linearly with the number of elements (times the depth).
local check = require("blockdiagram.check")
local diag = require("blockdiagram.diag")
local json_write = require("blockdiagram.json_write")
local loader = require("blockdiagram.loader")
local schedule = require("blockdiagram.schedule")
local system = require("blockdiagram.system")
local sorted_keys = require("utils").sorted_keys

local M = {}

local join = system.join
local null = json_write.null

-- Hidden source positions of flat model elements (not serialized).
M.positions = setmetatable({}, { __mode = "k" })

-- The mount path one level up ("" for a top-level one).
local function parent(path)
	return path:match("^(.*)/[^/]*$") or ""
end

-- Whether the declaring path `from` is p or below it.
local function at_or_below(from, p)
	return p == "" or from == p or from:sub(1, #p + 1) == p .. "/"
end

-- Identity of a connection by its two ends (nil for an absent end).
local function conn_key(src, tgt)
	return (src or "\0") .. "\1" .. (tgt or "\0")
end

-- The keys records are indexed by (see indexed).
local function key_of_conn(c) return conn_key(c.src, c.tgt) end
local function target_of(c) return c.target end
local function src_block_of(c) return c.src_block end

-- A connection end in messages ("nil" when absent).
local function end_text(e)
	return e == nil and "nil" or e
end

-- 4.1 / 4.2: merge(W, L) of two normalized systems at the same path.
local function merge(W, L)
	local R = { file = W.file, imports = {}, blocks = {}, node_configs = {}, configs = {},
		connections = {}, named = {}, unnamed = {}, removes = { blocks = {}, connections = {},
		configurations = {} }, schedules = {}, dups = {}, pos_of = {} }
	local function append(dst, src)
		for _, v in ipairs(src) do dst[#dst + 1] = v end
	end
	-- W's elements of `field`, then L's with a key W does not have; the
	-- positions of declared blocks and connections go with them
	local function by(key, field)
		local seen = {}
		for _, v in ipairs(W[field]) do
			seen[key(v)] = true
			R[field][#R[field] + 1] = v
			R.pos_of[v] = W.pos_of[v]
		end
		for _, v in ipairs(L[field]) do
			if not seen[key(v)] then
				R[field][#R[field] + 1] = v
				R.pos_of[v] = R.pos_of[v] or L.pos_of[v]
			end
		end
	end
	append(R.imports, W.imports)
	append(R.imports, L.imports)
	append(R.dups, W.dups)
	append(R.dups, L.dups)
	by(function(b) return b.name end, "blocks")
	by(function(c) return conn_key(c.src, c.tgt) end, "connections")
	by(function(n) return n.name end, "node_configs")
	by(function(m) return m.name end, "named")
	by(function(s) return s.trig end, "schedules")
	-- configurations: L loses every key W sets for the same reference
	local wkeys = {}
	for _, c in ipairs(W.configs) do
		R.configs[#R.configs + 1] = c
		wkeys[c.ref] = wkeys[c.ref] or {}
		for k in pairs(c.values) do wkeys[c.ref][k] = true end
	end
	for _, c in ipairs(L.configs) do
		local taken = wkeys[c.ref]
		if not taken then
			R.configs[#R.configs + 1] = c
		else
			local values, any = {}, false
			for k, v in pairs(c.values) do
				if not taken[k] then values[k] = v; any = true end
			end
			if any then R.configs[#R.configs + 1] = { ref = c.ref, values = values, pos = c.pos } end
		end
	end
	-- removes: union, each identical entry once
	local function union(field, key)
		local seen = {}
		for _, side in ipairs({ W, L }) do
			for _, r in ipairs(side.removes[field]) do
				local k = key(r)
				if not seen[k] then seen[k] = true; R.removes[field][#R.removes[field] + 1] = r end
			end
		end
	end
	union("blocks", function(r) return r.ref end)
	union("connections", function(r) return conn_key(r.src, r.tgt) end)
	union("configurations", function(r)
		if not r.keys then return r.ref .. "\1*" end
		local ks = {}
		for i, k in ipairs(r.keys) do ks[i] = k end
		table.sort(ks)
		return r.ref .. "\1" .. table.concat(ks, "\1")
	end)
	return R
end

-- A normalized system that declares nothing.
local EMPTY = system.EMPTY
local NOTHING = { imports = EMPTY, blocks = EMPTY, node_configs = EMPTY, configs = EMPTY,
	connections = EMPTY, named = EMPTY, unnamed = EMPTY, schedules = EMPTY, dups = EMPTY,
	removes = { blocks = EMPTY, connections = EMPTY, configurations = EMPTY }, pos_of = EMPTY }

-- 4.1: the system with its unnamed mounts merged in (earlier ones win).
local function reduce(S)
	local R = S
	if #S.unnamed > 0 then
		R = merge(S, NOTHING)
		for _, U in ipairs(S.unnamed) do R = merge(R, reduce(U)) end
	end
	return R
end

-- The flattening state. The indexes only some steps need (by
-- connection key, by configured block, by source block) are made by
-- `indexed` when first used; refs (what refers to a block) is kept only
-- when some system removes blocks (track_refs).
local function new_state(opts)
	return {
		opts = opts, warnings = {},
		imports = {},
		blocks = {}, block_list = {},
		cfgs = {},
		conns = {},
		refs = {}, hashes = {},
		ncs = {},
		removes = {}, scheds = {},
		seq = 0,
	}
end

-- st[name], made when first asked for: the records of st[list] grouped by
-- key_of(record, st) (records without one left out), in declaration order.
local function indexed(st, name, list, key_of)
	local idx = st[name]
	if idx then return idx end
	idx = {}
	for _, rec in ipairs(st[list]) do
		local k = key_of(rec, st)
		if k ~= nil then
			local l = idx[k]
			if not l then l = {}; idx[k] = l end
			l[#l + 1] = rec
		end
	end
	st[name] = idx
	return idx
end

-- Whether S or a system mounted in it (named or unnamed) removes blocks.
local function removes_blocks(S)
	if #S.removes.blocks > 0 then return true end
	for _, m in ipairs(S.named) do
		if removes_blocks(m.sys) then return true end
	end
	for _, U in ipairs(S.unnamed) do
		if removes_blocks(U) then return true end
	end
	return false
end

local function warn(st, pos, msg, subject, code)
	st.warnings[#st.warnings + 1] = diag.make("warning", pos, msg, subject, code)
end

-- Records that `ref` refers to the block fqn `target` (for removal).
local function add_ref(st, target, ref)
	if not st.track_refs then return end
	local l = st.refs[target]
	if not l then l = {}; st.refs[target] = l end
	l[#l + 1] = ref
end

-- Copies a config value declared at path p, rewriting "#ref" strings to
-- "#fqn" and recording each (with its chain-entry context) for removal
-- and checks. owner: the configuration entry or node configuration.
local rewrite_field

local function rewrite(st, v, p, owner, pos, list)
	if type(v) == "string" then
		if v:sub(1, 1) ~= "#" then return v end
		local fqn = join(p, v:sub(2))
		local h = { target = fqn, owner = owner, pos = diag.pos(pos.file, v, pos.jpath) }
		st.hashes[#st.hashes + 1] = h
		add_ref(st, fqn, { kind = "hash", rec = h })
		return "#" .. fqn, h
	end
	if type(v) ~= "table" then return v end
	local copy = {}
	if json_write.table_kind(v) == "array" then
		for i = 1, #v do copy[i] = rewrite(st, v[i], p, owner, pos, copy, nil) end
		return copy
	end
	local only = system.single_key(v)
	if only ~= nil then
		-- one key (the usual case): no order to keep, no list of keys
		rewrite_field(st, copy, v, only, p, owner, pos, list)
		return copy
	end
	for _, k in ipairs(sorted_keys(v)) do rewrite_field(st, copy, v, k, p, owner, pos, list) end
	return copy
end

-- Rewrites field k of the object v into copy (a chain entry's "#ref" in
-- field b remembers its list and entry, for removal).
function rewrite_field(st, copy, v, k, p, owner, pos, list)
	local x, h = rewrite(st, v[k], p, owner, pos)
	copy[k] = x
	if h and k == "b" and list then h.list, h.elem = list, copy end
end

-- A connection end e (valid: BLOCK or BLOCK.PORT) declared at p as an fqn
-- reference, and its block.
local function rewrite_end(p, e)
	if e == nil then return nil end
	local dot = e:find(".", 1, true)
	local fqn = join(p, e)
	if dot then return fqn, join(p, e:sub(1, dot - 1)) end
	return fqn, fqn
end

-- 4.3: records the reduced system S mounted at p (then its named mounts).
local function collect(st, S, p, d)
	for _, dup in ipairs(S.dups) do
		warn(st, dup.pos, "configuration key '" .. dup.key .. "' of block '" .. join(p, dup.ref)
			.. "' is set twice in one system; the first wins", { block = join(p, dup.ref), key = dup.key }, "duplicate-config-key")
	end
	for _, i in ipairs(S.imports) do
		if not st.imports[i.name] then st.imports[i.name] = i.pos end
	end
	for _, b in ipairs(S.blocks) do
		local rec = { fqn = join(p, b.name), type = b.type, from = p, pos = S.pos_of[b] }
		st.blocks[rec.fqn] = rec
		st.block_list[#st.block_list + 1] = rec
	end
	for _, n in ipairs(S.node_configs) do
		local rec = { name = n.name, type = n.type, from = p, depth = d, pos = n.pos }
		rec.config = rewrite(st, n.config, p, rec, n.pos)
		st.ncs[#st.ncs + 1] = rec
	end
	for _, c in ipairs(S.configs) do
		local rec = { target = join(p, c.ref), values = {}, from = p, depth = d, pos = c.pos }
		local only = system.single_key(c.values)
		if only ~= nil then
			rec.values[only] = rewrite(st, c.values[only], p, rec, c.pos)
		else
			for _, k in ipairs(sorted_keys(c.values)) do rec.values[k] = rewrite(st, c.values[k], p, rec, c.pos) end
		end
		st.cfgs[#st.cfgs + 1] = rec
		add_ref(st, rec.target, { kind = "config", rec = rec })
	end
	for _, c in ipairs(S.connections) do
		local src, src_block = rewrite_end(p, c.src)
		local tgt, tgt_block = rewrite_end(p, c.tgt)
		-- made with all its (eight) fields at once; config needs rec
		local pos = S.pos_of[c]
		local rec = { from = p, pos = pos, type = c.type, src = src, src_block = src_block,
			tgt = tgt, tgt_block = tgt_block, config = false }
		rec.config = c.config == nil and {} or rewrite(st, c.config, p, rec, pos)
		st.conns[#st.conns + 1] = rec
		if rec.src_block then add_ref(st, rec.src_block, { kind = "conn", rec = rec }) end
		if rec.tgt_block and rec.tgt_block ~= rec.src_block then
			add_ref(st, rec.tgt_block, { kind = "conn", rec = rec })
		end
	end
	local seq = #st.removes
	for _, kind in ipairs({ "blocks", "connections", "configurations" }) do
		for _, r in ipairs(S.removes[kind]) do
			seq = seq + 1
			st.removes[#st.removes + 1] = { kind = kind, from = p, depth = d, seq = seq, entry = r }
		end
	end
	for _, s in ipairs(S.schedules) do
		st.seq = st.seq + 1
		local rec = { trig = join(p, s.trig), plugin = s.plugin, from = p, depth = d, pos = s.pos,
			seq = st.seq }
		if s.blocks then
			rec.blocks = {}
			for i, b in ipairs(s.blocks) do
				rec.blocks[i] = join(p, b)
				add_ref(st, rec.blocks[i], { kind = "sched_block", rec = rec, target = rec.blocks[i] })
			end
		end
		if s.options then rec.options = rewrite(st, s.options, p, rec, s.pos) end
		add_ref(st, rec.trig, { kind = "sched_trig", rec = rec })
		st.scheds[#st.scheds + 1] = rec
	end
	-- each mount is let go of once recorded: what is recorded is all the
	-- later steps need, and the garbage can go while the rest is collected
	local named = S.named
	for i = 1, #named do
		local m = named[i]
		named[i] = false
		collect(st, reduce(m.sys), join(p, m.name), d + 1)
	end
end

-- collect of the merged root system st.root, which st lets go of.
local function collect_root(st)
	local root = st.root
	st.root = nil
	collect(st, root, "", 0)
end

-- 4.4 ordering: deeper declaring path first, then byte order, then seq.
local function by_depth_then_path(a, b)
	if a.depth ~= b.depth then return a.depth > b.depth end
	if a.from ~= b.from then return a.from < b.from end
	return a.seq < b.seq
end

-- Whether a recorded reference still exists (not deleted by a removal).
local function live(ref)
	local r = ref.rec
	if ref.kind == "hash" then return not r.dead and not r.owner.deleted end
	if ref.kind == "sched_block" then
		if r.deleted then return false end
		for _, b in ipairs(r.blocks) do
			if b == ref.target then return true end
		end
		return false
	end
	return not r.deleted
end

-- The declaring path of a reference.
local function ref_from(ref)
	if ref.kind == "hash" then return ref.rec.owner.from end
	return ref.rec.from
end

local function remove_from_list(list, x)
	for i = #list, 1, -1 do
		if list[i] == x then table.remove(list, i) end
	end
end

-- 4.4 remove.blocks; raises when the block is missing or still referenced.
local function remove_block(st, r)
	local p, e = r.from, r.entry
	local x = join(p, e.ref)
	local b = st.blocks[x]
	if not b or b.deleted or not at_or_below(b.from, p) then
		diag.raise(e.pos, "remove: no block '" .. x .. "' at or below this system", { block = x }, "remove-missing")
	end
	b.deleted = true
	for _, ref in ipairs(st.refs[x] or {}) do
		if live(ref) then
			local kept = not at_or_below(ref_from(ref), p)
			if ref.kind == "hash" then
				if kept or not ref.rec.list then kept = true
				else
					remove_from_list(ref.rec.list, ref.rec.elem)
					ref.rec.dead = true
				end
			elseif not kept then
				if ref.kind == "sched_block" then remove_from_list(ref.rec.blocks, x)
				else ref.rec.deleted = true end
			end
			if kept then
				diag.raise(ref.rec.pos, "block '" .. x
					.. "' was removed at " .. diag.where(e.pos) .. " but is still referenced here", { block = x }, "removed-ref")
			end
		end
	end
end

-- 4.4 remove.connections; raises when no such connection is at or below.
local function remove_connection(st, r)
	local p, e = r.from, r.entry
	local src = rewrite_end(p, e.src)
	local tgt = rewrite_end(p, e.tgt)
	for _, c in ipairs(indexed(st, "conns_by_key", "conns", key_of_conn)[conn_key(src, tgt)] or {}) do
		if not c.deleted and at_or_below(c.from, p) then
			c.deleted = true
			return
		end
	end
	diag.raise(e.pos, "remove: no connection '" .. end_text(src) .. "' -> '" .. end_text(tgt)
		.. "' at or below this system", diag.connection(src, tgt), "remove-missing")
end

-- 4.4 remove.configurations; raises when nothing is there to remove.
local function remove_configuration(st, r)
	local p, e = r.from, r.entry
	local x = join(p, e.ref)
	local entries = {}
	for _, c in ipairs(indexed(st, "cfgs_by_block", "cfgs", target_of)[x] or {}) do
		if not c.deleted and at_or_below(c.from, p) then entries[#entries + 1] = c end
	end
	if not e.keys then
		local any = false
		for _, c in ipairs(entries) do
			if next(c.values) ~= nil then any = true end
			c.deleted = true
		end
		if not any then
			diag.raise(e.pos, "remove: block '" .. x .. "' has no configuration at or below this system", { block = x },
				"remove-missing")
		end
		return
	end
	for _, k in ipairs(e.keys) do
		local any = false
		for _, c in ipairs(entries) do
			if c.values[k] ~= nil then c.values[k] = nil; any = true end
		end
		if not any then
			diag.raise(e.pos, "remove: block '" .. x .. "' has no configuration key '" .. k
				.. "' at or below this system", { block = x, key = k }, "remove-missing")
		end
	end
end

local function apply_removes(st)
	table.sort(st.removes, by_depth_then_path)
	for _, r in ipairs(st.removes) do
		if r.kind == "blocks" then remove_block(st, r)
		elseif r.kind == "connections" then remove_connection(st, r)
		else remove_configuration(st, r) end
	end
end

-- Whether the block fqn x exists (and was not removed).
local function block_live(st, x)
	local b = st.blocks[x]
	return b ~= nil and not b.deleted
end

-- The resolved configuration of block x: values (key -> value) and win
-- (key -> the record that set it: a configuration or a schedule, with its
-- from, depth and pos).
local function resolved(st, x)
	local r = st.resolved[x]
	if not r then r = { values = {}, win = {} }; st.resolved[x] = r end
	return r
end

-- 4.5: per block and key, the value declared closest to the root.
local function resolve_configs(st)
	st.resolved = {}
	for _, c in ipairs(st.cfgs) do
		if not c.deleted then
			if not block_live(st, c.target) then
				diag.raise(c.pos, "configuration of unknown block '" .. c.target .. "'", { block = c.target },
					"unknown-config-block")
			end
			local r = resolved(st, c.target)
			for k, v in pairs(c.values) do
				local w = r.win[k]
				if w == nil or c.depth < w.depth then r.values[k], r.win[k] = v, c end
			end
		end
	end
end

-- 4.6: global node configurations, closest to the root wins.
local function resolve_node_configs(st)
	st.node_configs = {}
	for _, n in ipairs(st.ncs) do
		local cur = st.node_configs[n.name]
		local wins = not cur or n.depth < cur.depth or (n.depth == cur.depth and n.from < cur.from)
		local loser, winner = n, cur
		if wins then loser, winner = cur, n; st.node_configs[n.name] = n end
		if loser and loser.depth == winner.depth and loser.from ~= winner.from
			and json_write.encode({ loser.type, loser.config }) ~= json_write.encode({ winner.type, winner.config }) then
			warn(st, loser.pos, "node configuration '" .. n.name .. "' is also declared in '" .. loser.from
				.. "'; the one from '" .. winner.from .. "' wins", { node_config = n.name }, "node-config-clash")
		end
	end
end

-- Raises unless the connection end e (of c, block x) is absent or its
-- block exists.
local function check_end(st, c, e, x)
	if e and not block_live(st, x) then
		local subject = diag.connection(c.src, c.tgt)
		subject.block = x
		diag.raise(c.pos, "connection end '" .. e .. "': unknown block '" .. x .. "'", subject, "unknown-block")
	end
end

-- Whether v names a node configuration ("&name") that does not exist.
local function unknown_node_ref(st, v)
	return type(v) == "string" and v:sub(1, 1) == "&" and not st.node_configs[v:sub(2)]
end

-- Raises for the first value (keys in byte order) of the config values
-- that names an unknown node configuration. The keys are only sorted when
-- there is one (almost never).
local function check_node_refs(st, values, pos)
	local any = false
	for _, v in pairs(values) do
		if unknown_node_ref(st, v) then any = true; break end
	end
	if not any then return end
	for _, k in ipairs(sorted_keys(values)) do
		local v = values[k]
		if unknown_node_ref(st, v) then
			diag.raise(diag.pos(pos.file, v, pos.jpath), "unknown node configuration '" .. v .. "'",
				{ node_config = v:sub(2) }, "unknown-node-config")
		end
	end
end

-- 4.8: catalog-free checks.
local function check_refs(st)
	for _, c in ipairs(st.conns) do
		if not c.deleted then
			check_end(st, c, c.src, c.src_block)
			check_end(st, c, c.tgt, c.tgt_block)
		end
	end
	for _, h in ipairs(st.hashes) do
		if not h.dead and not h.owner.deleted and not block_live(st, h.target) then
			diag.raise(h.pos, "reference '#" .. h.target .. "': unknown block '" .. h.target .. "'", { block = h.target },
				"unknown-block")
		end
	end
	local seen = {}
	for _, c in ipairs(st.conns) do
		if not c.deleted then
			local key = conn_key(c.src, c.tgt)
			local first = seen[key]
			if first then
				diag.raise(c.pos, "duplicate connection '" .. end_text(c.src) .. "' -> '" .. end_text(c.tgt)
					.. "' (also declared at " .. diag.where(first.pos) .. ")", diag.connection(c.src, c.tgt),
					"duplicate-connection")
			end
			seen[key] = c
		end
	end
	for _, c in ipairs(st.cfgs) do
		if not c.deleted then check_node_refs(st, c.values, c.pos) end
	end
	for _, c in ipairs(st.conns) do
		if not c.deleted then check_node_refs(st, c.config, c.pos) end
	end
end

-- Kind and attributes of a block type: from the catalog, else the
-- built-in table of the standard blocks.
local BUILTIN = {
	["ubx/trig"] = { kind = "cblock", trigger = true },
	["ubx/ptrig"] = { kind = "cblock", trigger = true, active = true },
	["ubx/lfds_cyclic"] = { kind = "iblock" }, ["ubx/mqueue"] = { kind = "iblock" },
	["ubx/iconst"] = { kind = "iblock" }, ["ubx/hexdump"] = { kind = "iblock" },
}

-- Kind and attributes of block type typ; never fails.
function M.classify(catalog, typ)
	return catalog and check.classify(catalog, typ) or BUILTIN[typ] or { kind = "cblock" }
end

-- The flat model (a Lua table) of the current state. The final one takes
-- the resolved config tables as they are; one made for a schedule plugin
-- copies them (later schedules still add to them).
local function build_flat(st, final)
	local flat = { version = 1, imports = {}, blocks = {}, configurations = {}, connections = {},
		node_configurations = {} }
	for name in pairs(st.imports) do flat.imports[#flat.imports + 1] = name end
	table.sort(flat.imports)
	M.positions[flat.imports] = st.imports
	-- Sorted as strings (fqns are unique): no Lua comparison function.
	local fqns = {}
	for _, b in ipairs(st.block_list) do
		if not b.deleted then fqns[#fqns + 1] = b.fqn end
	end
	table.sort(fqns)
	for _, fqn in ipairs(fqns) do
		local b = st.blocks[fqn]
		local e = { name = b.fqn, type = b.type, from = b.from }
		M.positions[e] = b.pos
		flat.blocks[#flat.blocks + 1] = e
		local r = st.resolved[b.fqn]
		if r and next(r.values) ~= nil then
			local c = { name = b.fqn, config = final and r.values or {}, from = {} }
			local pos = {}
			for k, v in pairs(r.values) do
				local w = r.win[k]
				-- a configuration's value at its key's line; a schedule's at the schedule
				c.config[k], c.from[k], pos[k] = v, w.from, w.values and diag.key_pos(w.pos, k) or w.pos
			end
			M.positions[c] = pos
			flat.configurations[#flat.configurations + 1] = c
		end
	end
	-- By source, then target, an absent end first: the order of their keys
	-- (src or "\0") .. "\1" .. (tgt or "\0"), as no character of a
	-- reference sorts before "\1"; the keys of the live connections are
	-- unique (check_refs).
	local keys, by_key = {}, {}
	for _, c in ipairs(st.conns) do
		if not c.deleted then
			local key = conn_key(c.src, c.tgt)
			keys[#keys + 1] = key; by_key[key] = c
		end
	end
	table.sort(keys)
	for _, key in ipairs(keys) do
		local c = by_key[key]
		-- port to port: the default iblock type
		local ports = c.src ~= nil and c.tgt ~= nil and c.src ~= c.src_block and c.tgt ~= c.tgt_block
		local e = { src = c.src == nil and null or c.src, tgt = c.tgt == nil and null or c.tgt,
			type = c.type or (ports and "ubx/lfds_cyclic" or nil), config = c.config, from = c.from }
		M.positions[e] = c.pos
		flat.connections[#flat.connections + 1] = e
	end
	for name, n in pairs(st.node_configs) do
		local e = { type = n.type, config = n.config, from = n.from }
		M.positions[e] = n.pos
		flat.node_configurations[name] = e
	end
	return flat
end

-- The deepest mount path at or above both mount paths a and b.
local function junction(a, b)
	if a == b then return a end
	local n = math.min(#a, #b)
	local last, i = 0, 1 -- last: the end of the last common whole segment
	while i <= n and a:byte(i) == b:byte(i) do
		if a:byte(i) == 47 then last = i - 1 end -- "/"
		i = i + 1
	end
	if i > n then
		-- one is a prefix of the other: the shorter one, if a segment ends there
		local longer = #a > #b and a or b
		if longer:byte(n + 1) == 47 then return longer:sub(1, n) end
	end
	return a:sub(1, last)
end

-- The junction of the mount paths declaring the ends of connection c;
-- nil unless it is live and has both ends (the key of conns_by_junction).
local function junction_of(c, st)
	if c.deleted or not (c.src and c.tgt) then return nil end
	return junction(st.blocks[c.src_block].from, st.blocks[c.tgt_block].from)
end

-- The nodes and edges of a schedule entry (4.7).
local function schedule_graph(st, s, catalog)
	local p = s.trig_from
	local nodes, is_node = {}, {}
	local function add(x)
		if not is_node[x] then is_node[x] = true; nodes[#nodes + 1] = x end
	end
	if s.blocks then
		for _, x in ipairs(s.blocks) do
			if not block_live(st, x) then
				diag.raise(s.pos, "schedule of '" .. s.trig .. "': unknown block '" .. x .. "'", { block = s.trig }, "schedule-block")
			end
			add(x)
		end
	else
		for _, b in ipairs(st.by_from[p] or {}) do
			local k = M.classify(catalog, b.type)
			if k.kind == "cblock" and not k.trigger and not k.active then add(b.fqn) end
		end
		for _, m in ipairs(sorted_keys(st.children[p] or {})) do
			local trigs = {}
			for _, b in ipairs(st.by_from[m] or {}) do
				if b.type == "ubx/trig" then trigs[#trigs + 1] = b.fqn end
			end
			if #trigs ~= 1 then
				diag.raise(s.pos, "schedule of '" .. s.trig .. "': subsystem '" .. m .. "' has "
					.. (#trigs == 0 and "no" or "several") .. " ubx/trig at its top level; list the blocks to schedule in 'blocks'",
					{ block = s.trig }, "schedule-subsystem")
			end
			add(trigs[1])
		end
	end
	local by_path = {}
	for _, x in ipairs(nodes) do
		local f = st.blocks[x].from
		by_path[f] = by_path[f] or {}
		table.insert(by_path[f], x)
	end
	local owners = {}
	local function owner(x)
		if is_node[x] then return x end
		local o = owners[x]
		if o ~= nil then return o or nil end
		local b = st.blocks[x]
		o = false
		if b and b.from ~= p and at_or_below(b.from, p) then
			local a = b.from
			while a ~= p do
				local c = by_path[a]
				if c then
					if #c == 1 then o = c[1] end
					break
				end
				a = parent(a)
			end
		end
		owners[x] = o
		return o or nil
	end
	local edges, seen = {}, {}
	local function edge(c)
		if not c.deleted and c.src and c.tgt then
			local a, t = owner(c.src_block), owner(c.tgt_block)
			if a and t and a ~= t then
				local k = a .. "\1" .. t
				if not seen[k] then seen[k] = true; edges[#edges + 1] = { a, t } end
			end
		end
	end
	if not s.blocks then
		-- The nodes are blocks of p and one trig per mount of p, so the two
		-- ends of an edge have different owners only when their mount
		-- paths part at p (the order of the edges does not matter).
		for _, c in ipairs(indexed(st, "conns_by_junction", "conns", junction_of)[p] or {}) do edge(c) end
		return nodes, edges
	end
	-- Listed nodes may be anywhere below p; only blocks at or below the
	-- declaring path can have an owner, so the connections from the mount
	-- tree below it are all the edges.
	local conns_by_src = indexed(st, "conns_by_src", "conns", src_block_of)
	local stack = { p }
	local visited = {}
	while #stack > 0 do
		local path = table.remove(stack)
		if not visited[path] then
			visited[path] = true
			for _, b in ipairs(st.by_from[path] or {}) do
				for _, c in ipairs(conns_by_src[b.fqn] or {}) do edge(c) end
			end
			for m in pairs(st.children[path] or {}) do stack[#stack + 1] = m end
		end
	end
	return nodes, edges
end

-- The plugin path: opts.plugin_path, then UBX_PLUGIN_PATH.
local function plugin_dirs(opts)
	local dirs = {}
	for _, d in ipairs(opts.plugin_path or {}) do dirs[#dirs + 1] = d end
	for d in (os.getenv("UBX_PLUGIN_PATH") or ""):gmatch("[^:]+") do dirs[#dirs + 1] = d end
	return dirs
end

-- 4.7: computes every schedule and turns it into configurations.
local function run_schedules(st)
	if #st.scheds == 0 then return end
	local opts, catalog = st.opts, st.opts.catalog
	st.by_from, st.children = {}, {}
	for _, b in ipairs(st.block_list) do
		if not b.deleted then
			local l = st.by_from[b.from]
			if not l then l = {}; st.by_from[b.from] = l end
			l[#l + 1] = b
			local a = b.from
			while a ~= "" do
				local pa = parent(a)
				st.children[pa] = st.children[pa] or {}
				if st.children[pa][a] then break end
				st.children[pa][a] = true
				a = pa
			end
		end
	end
	local flat
	table.sort(st.scheds, by_depth_then_path)
	for _, s in ipairs(st.scheds) do
		if not s.deleted then
			if not block_live(st, s.trig) then
				diag.raise(s.pos, "schedule: unknown trig block '" .. s.trig .. "'", { block = s.trig }, "schedule-trig")
			end
			s.trig_from = s.from
			local result
			if s.plugin == "dataflow" then
				local nodes, edges = schedule_graph(st, s, catalog)
				result = { chain0 = schedule.dataflow(nodes, edges, function(a, b)
					warn(st, s.pos, "schedule of '" .. s.trig .. "': cycle: ignoring edge '" .. a .. "' -> '" .. b .. "'",
						{ block = s.trig }, "schedule-cycle")
				end) }
			else
				local dirs = plugin_dirs(opts)
				local kind, path = schedule.find(s.plugin, dirs)
				if not kind then
					diag.raise(s.pos, "schedule plugin '" .. s.plugin .. "' not found (plugin path: "
						.. table.concat(dirs, ":") .. ")", { block = s.trig }, "schedule-plugin")
				end
				flat = flat or build_flat(st)
				local request = { trig = s.trig, plugin = s.plugin, from = s.from, blocks = s.blocks,
					options = s.options }
				local ans, err = schedule.run(s.plugin, kind, path, request, flat, opts.plugin_timeout or 10)
				if not ans then diag.raise(s.pos, err, { block = s.trig }, "schedule-plugin") end
				local bad = schedule.check_answer(ans, function(x) return block_live(st, x) end)
				if bad then
					diag.raise(s.pos, "schedule plugin '" .. s.plugin .. "' answered an invalid schedule: " .. bad,
						{ block = s.trig }, "schedule-plugin")
				end
				result = ans
			end
			local r = resolved(st, s.trig)
			for _, k in ipairs(sorted_keys(result)) do
				local w = r.win[k]
				if w ~= nil and w.from == s.from then
					warn(st, s.pos, "configuration key '" .. k .. "' of block '" .. s.trig
						.. "' is set twice in one system; the first wins", { block = s.trig, key = k }, "duplicate-config-key")
				elseif w == nil or s.depth < w.depth then
					r.values[k], r.win[k] = result[k], s
				end
			end
		end
	end
end

-- The validation context of a loaded (marked) system table.
local function system_ctx(raw)
	local info = system.info(raw)
	return { file = info.file, json = info.json, jbase = info.jbase or "$", lbase = "" }
end

-- The flat model of the files and the extra systems; raises an error
-- diagnostic. A plain function, not a closure over the state: a compiled
-- trace may keep the functions it runs alive, and a closure would keep the
-- whole state (every record of the flattening) alive with it.
local function flatten_state(st, files, extra)
	local merged
	for _, f in ipairs(files) do
		local raw = loader.load_root(f)
		local R = reduce(system.normalize(raw, system_ctx(raw)))
		raw = nil -- (a dead local still holds its value) the normalized form is all that is needed
		merged = merged and merge(R, merged) or R
	end
	for _, t in ipairs(extra) do
		local R = reduce(system.normalize(t, { file = "-a", json = false, lbase = "" }))
		merged = merged and merge(R, merged) or R
	end
	if not merged then diag.raise(nil, "no usc file given") end
	st.track_refs = removes_blocks(merged)
	st.root, merged = merged, nil
	collect_root(st)
	apply_removes(st)
	resolve_configs(st)
	resolve_node_configs(st)
	check_refs(st)
	run_schedules(st)
	return build_flat(st, true)
end

-- Flattens the files (a list of paths, or one comma-separated string).
-- Returns flat, diagnostics; flat is nil when there is an error (then the
-- last diagnostic is that error).
function M.flatten(files, opts)
	opts = opts or {}
	if type(files) == "string" then
		local list = {}
		for f in files:gmatch("[^,]+") do list[#list + 1] = f end
		files = list
	end
	diag.reset()
	loader.usc_path = opts.usc_path or {}
	local st = new_state(opts)
	loader.begin()
	local ok, res = pcall(flatten_state, st, files, opts.extra or {})
	loader.finish()
	local diags = st.warnings
	-- Compiled traces may keep the state itself alive (LuaJIT 2.1 was seen
	-- to); its records must not live on with it.
	for k in pairs(st) do st[k] = nil end
	if opts.werror then diag.promote(diags) end
	if not ok then
		diags[#diags + 1] = diag.from_error(res)
		return nil, diags
	end
	if opts.werror and diag.has_errors(diags) then return nil, diags end
	-- input files named by configs: relative to the file that set them (4.9)
	if opts.catalog then require("blockdiagram.file_configs").resolve(res, opts.catalog) end
	return res, diags
end

return M
