-- ubx/system.lua: the instantiation layer: turns a checked flat model
-- (composition.md section 6) into blocks of a node: imports, creation,
-- configuration, connections, then init/start/stop in life-cycle order.
--
-- Every user-facing failure raises error({ ubx_error = "FILE:LINE: msg" }, 0)
-- (see S.is_error); the caller destroys the node, which stops and removes
-- whatever exists, so nothing is left half-started.
local ffi = require("ffi")
local core = require("ubx.core")
local value = require("ubx.value")
local C = core.C

local S = {}

local table_new = require("table.new")

local UBX_BLOCK_IBLOCK = C.UBX_BLOCK_IBLOCK
local UBX_BLOCK_ATTR_ACTIVE = C.UBX_BLOCK_ATTR_ACTIVE
local DEFAULT_CONNECTION = "ubx/lfds_cyclic"

-- Raises a user error located at `where`: "FILE:LINE", or a place made by
-- sys.locate (its FILE:LINE is searched only when an error needs it). No
-- closures on the paths run per element: they keep LuaJIT from compiling.
local function raise(where, fmt, ...)
  if type(where) == "table" then where = where[1](where[2].flat, where[3], where[4], where[5]) end
  error({ ubx_error = where .. ": " .. string.format(fmt, ...) }, 0)
end

-- Whether err (from pcall) is a user error; returns its message.
function S.is_error(err)
  return type(err) == "table" and err.ubx_error ~= nil, type(err) == "table" and err.ubx_error
end

local function cstr(p)
  return p ~= nil and ffi.string(p) or nil
end

-- A new instantiation of `flat` into node `nd`.
-- opts.locate(flat, kind, name, key) -> "FILE:LINE" places an element of
-- the flat model, as bd.locate: kind "import", "block", "configuration"
-- (key: a config key) or "connection" (name: src or tgt, key: tgt).
-- opts.null is the JSON null of the flat model (an absent connection end).
-- opts.position(element) -> the element's position in the sources or nil,
-- and opts.where(position) -> "FILE:LINE" (bd.position, bd.where): with
-- them, blocks and connections are placed without the flat model, which
-- the caller may then let go of once they are made (see S.connect).
function S.new(nd, flat, opts)
  local sys = {
    node = nd, flat = flat, null = opts.null,
    blocks = {},     -- fqn -> ubx_block_t*
    -- fqn -> where it was declared: its position in the sources when the
    -- flat model has one (opts.position; a place in the sources is one
    -- table for all the elements declared there), else "block" (a block
    -- of the model) or the connection whose iblock it is, located by name
    -- when an error needs it. Not a "FILE:LINE" text per block: finding a
    -- line costs, and almost never is one needed.
    where = {},
    created = {},    -- every block this instantiation made, in creation order
    started = {},    -- blocks started, in start order
    protos = {},     -- block type -> { deps = { config name -> true } }
    -- block fqn -> config key -> the position of the value that won (the
    -- one opts.position gives a configuration entry; kept by S.configure
    -- so that an init failure about a config is placed where its value was
    -- written after the model's configurations are let go of).
    config_pos = {},
  }
  -- A place to report: searched only when an error is raised (see raise).
  sys.locate = function(kind, name, key) return { opts.locate, sys, kind, name, key } end
  sys.position = opts.position or function() return nil end
  sys.where_of = opts.where
  sys.ctx = {
    node = nd, types = {},
    resolve_block = function(fqn) return sys.blocks[fqn] or C.ubx_block_get(nd, fqn) end,
  }
  return sys
end

-- A connection end of the flat model: nil when absent (JSON null).
local function endpoint_name(sys, e)
  if e == sys.null then return nil end
  return e
end

-- The module directories, for error messages.
local function module_path(nd)
  local dirs = {}
  for i = 0, tonumber(C.ubx_node_num_module_dirs(nd)) - 1 do
    dirs[#dirs + 1] = ffi.string(C.ubx_node_module_dir(nd, i))
  end
  return table.concat(dirs, ":")
end

local function module_exists(nd, name)
  local buf = ffi.new("char[4096]")
  return C.ubx_module_find(nd, name, buf, 4096) == 0
end

local function load_module(sys, name, where)
  local rc = C.ubx_module_load(sys.node, name)
  if rc == C.UBX_EMODULE_NOTFOUND then
    raise(where, "unknown module '%s'\n  module path: %s", name, module_path(sys.node))
  elseif rc ~= 0 then
    raise(where, "module '%s' failed to load: %s", name, core.why(sys.node, rc))
  end
end

-- Loads the modules: "stdtypes" first (other modules' types build on it),
-- then the flat model's imports in order, then, for a connection whose
-- iblock type no import provides, the module named like the type's last
-- path component (so the default ubx/lfds_cyclic needs no import).
function S.import(sys)
  local imports = sys.flat.imports or {}
  local nd = sys.node
  local listed = {}
  for _, name in ipairs(imports) do listed[name] = true end
  if listed.stdtypes or module_exists(nd, "stdtypes") then
    load_module(sys, "stdtypes", sys.locate("import", "stdtypes"))
  end
  for _, name in ipairs(imports) do
    if name ~= "stdtypes" then load_module(sys, name, sys.locate("import", name)) end
  end
  local seen = {}
  for _, c in ipairs(sys.flat.connections or {}) do
    local t = c.type
    if t and not seen[t] and C.ubx_proto_get(nd, t) == nil then
      local mod = t:match("([^/]+)$")
      if module_exists(nd, mod) then
        local src, tgt = endpoint_name(sys, c.src), endpoint_name(sys, c.tgt)
        load_module(sys, mod, sys.locate("connection", src or tgt, tgt))
      end
    end
    if t then seen[t] = true end
  end
end

-- Names of the prototype's configs other configs or ports depend on
-- (type_config, len_config, count_config): these are set first.
local function proto_deps(sys, b)
  local pname = ffi.string(b.proto.name)
  local info = sys.protos[pname]
  if info then return info end
  info = { deps = {} }
  local names = {}
  local cfgs = b.proto.configs
  local i = 0
  while cfgs ~= nil and cfgs[i].name ~= nil do
    names[#names + 1] = cfgs[i].type_config
    names[#names + 1] = cfgs[i].len_config
    names[#names + 1] = cfgs[i].count_config
    i = i + 1
  end
  local ports = b.proto.ports
  i = 0
  while ports ~= nil and ports[i].name ~= nil do
    names[#names + 1] = ports[i].type_config
    names[#names + 1] = ports[i].len_config
    i = i + 1
  end
  for _, p in ipairs(names) do
    if p ~= nil then info.deps[ffi.string(p)] = true end
  end
  sys.protos[pname] = info
  return info
end

local function block_type(b)
  return ffi.string(b.proto.name)
end

-- "a, b, c": the sorted names of n C objects (configs or ports) of a block.
local function names_of(objs, n)
  local names = {}
  for i = 0, tonumber(n) - 1 do names[#names + 1] = ffi.string(objs[i].name) end
  table.sort(names)
  return table.concat(names, ", ")
end

local function config_names(b)
  return names_of(b.configs, b.num_configs)
end

local function port_names(b)
  return names_of(b.ports, b.num_ports)
end

-- The error out-parameter of ubx_block_create, one for every call.
local create_err = ffi.new("int[1]")

-- The place of connection c in errors (made only when one is raised).
local function conn_place(sys, c)
  return sys.locate("connection", c.src or c.tgt, c.tgt)
end

-- The place of what sys.where keeps for block `name`.
local function place_of(sys, name, kept)
  if kept == "block" then return sys.locate("block", name) end
  if kept.file ~= nil then return sys.where_of(kept) end -- a position
  return conn_place(sys, kept)
end

-- What sys.where keeps for an element e of the flat model declared as
-- `kept` ("block" or a connection): its position, when it has one in a
-- file.
local function declared(sys, e, kept)
  local pos = sys.position(e)
  if pos ~= nil and pos.file ~= nil and sys.where_of then return pos end
  return kept
end

-- Creates block `name` of `type_name`, declared as `kept` says (see
-- sys.where); raises there on failure.
local function create_block(sys, type_name, name, kept)
  local err = create_err
  local b = C.ubx_block_create(sys.node, type_name, name, err)
  if b == nil then
    local where = place_of(sys, name, kept)
    if err[0] == C.UBX_ENOPROTO then
      raise(where, "block '%s': unknown block type '%s' (is its module imported?)", name, type_name)
    end
    raise(where, "block '%s' (%s): cannot create: %s", name, type_name, core.why(sys.node, err[0]))
  end
  sys.blocks[name] = b
  sys.where[name] = kept
  sys.created[#sys.created + 1] = b
  return b
end

-- Creates every block of the model, in preinit.
function S.create(sys)
  for _, blk in ipairs(sys.flat.blocks or {}) do
    create_block(sys, blk.type, blk.name, declared(sys, blk, "block"))
  end
end

local function label_of(b)
  return string.format("block '%s' (%s)", ffi.string(b.name), block_type(b))
end

-- The owner of block b's configs in messages (kind as apply_configs
-- takes it): "connection NAME" for a connection's iblock, else its
-- label_of. Made only when an error needs it.
local function label_text(b, kind)
  if kind == "connection" then return "connection " .. ffi.string(b.name) end
  return label_of(b)
end

-- Resolves a top-level "&name" node configuration reference for config
-- `cfg`; returns the value to write.
local function resolve_nodecfg(sys, b, v, cfg, key, kind, name, wkey)
  if type(v) ~= "string" or v:byte(1) ~= 38 then return v end -- "&"
  local label = label_text(b, kind)
  local where = sys.locate(kind, name, wkey)
  local ref = v:sub(2)
  local nc = (sys.flat.node_configurations or {})[ref]
  if not nc then raise(where, "%s: config '%s': unknown node configuration '%s'", label, key, v) end
  local want = ffi.string(cfg.type.name)
  if nc.type ~= want then
    raise(where, "%s: config '%s': node configuration '%s' has type '%s', the config expects '%s'",
          label, key, ref, tostring(nc.type), want)
  end
  return nc.config
end

-- Sets one existing config from a Lua value, checking it against the
-- config's type and bounds first. Errors name the owner as label_text(b,
-- kind) and are placed at sys.locate(kind, name, wkey), both made only
-- when one is raised.
local function set_config(sys, b, cfg, key, v, kind, name, wkey)
  v = resolve_nodecfg(sys, b, v, cfg, key, kind, name, wkey)
  local ok, buf, len = pcall(value.encode, sys.ctx, ffi.string(cfg.type.name), v, key)
  if not ok then
    local label = label_text(b, kind)
    if type(buf) == "table" and buf.value_error then
      -- "KEY: problem" for the value itself, "at KEY.f[2]: problem" inside it
      local msg = buf.value_error
      if msg:sub(1, #key + 2) == key .. ": " then msg = msg:sub(#key + 3) else msg = "at " .. msg end
      raise(sys.locate(kind, name, wkey), "%s: config '%s': %s", label, key, msg)
    end
    error(buf, 0)
  end
  if len == 0 then return end
  local min, max = tonumber(cfg.min), tonumber(cfg.max)
  if len < min or (max ~= 0 and len > max) then
    local label = label_text(b, kind)
    if len < min then raise(sys.locate(kind, name, wkey), "%s: config '%s': at least %d values, got %d", label, key, min, len) end
    raise(sys.locate(kind, name, wkey), "%s: config '%s': at most %d values, got %d", label, key, max, len)
  end
  local rc = C.ubx_config_set(b, key, buf, len)
  if rc ~= 0 then
    -- the core's detail without what the message says already: the
    -- block's name and this config's
    local why = core.why(sys.node, rc)
    for _, lead in ipairs({ ffi.string(b.name) .. ": ", "config '" .. key .. "': " }) do
      if why:sub(1, #lead) == lead then why = why:sub(#lead + 1) end
    end
    raise(sys.locate(kind, name, wkey), "%s: config '%s': %s", label_text(b, kind), key, why)
  end
end

-- Applies a config table to block b: first the configs others depend on
-- (num_chains, type_name, data_len ...), then the rest by name; a config
-- that does not exist yet is retried after the others, since setting them
-- may create it (chain1 after num_chains). Errors are placed with
-- sys.locate(kind, name, key); a configuration's key is the config key.
-- kind "connection" is a connection's iblock (see label_text).
local first_keys, rest_keys = {}, {}

local function apply_configs(sys, b, config, kind, name, key)
  local deps = proto_deps(sys, b).deps
  -- The sorted keys, those in deps first: each group sorted on its own.
  -- The two lists are reused from block to block (apply_configs does not
  -- nest): one pair per block would be most of what configuring allocates.
  local first, rest = first_keys, rest_keys
  local nf, nr = 0, 0
  for k in pairs(config) do
    if deps[k] then nf = nf + 1 first[nf] = k else nr = nr + 1 rest[nr] = k end
  end
  for i = nf + 1, #first do first[i] = nil end
  for i = nr + 1, #rest do rest[i] = nil end
  if nf > 1 then table.sort(first) end
  if nr > 1 then table.sort(rest) end
  for i = 1, nr do first[nf + i] = rest[i] end
  local pending = first
  while #pending > 0 do
    local later
    for _, k in ipairs(pending) do
      local cfg = C.ubx_config_get(b, k)
      if cfg == nil then
        later = later or {}
        later[#later + 1] = k
      else
        set_config(sys, b, cfg, k, config[k], kind, name, kind == "configuration" and k or key)
      end
    end
    if later and #later == #pending then
      local k = later[1]
      raise(sys.locate(kind, name, kind == "configuration" and k or key), "%s: unknown config '%s' (configs: %s)",
            label_text(b, kind), tostring(k), config_names(b))
    end
    pending = later or {}
  end
end

-- Applies every configuration entry of the model.
function S.configure(sys)
  for _, entry in ipairs(sys.flat.configurations or {}) do
    local b = sys.blocks[entry.name]
    if not b then
      raise(sys.locate("configuration", entry.name), "configuration of unknown block '%s'", entry.name)
    end
    apply_configs(sys, b, entry.config or {}, "configuration", entry.name)
    sys.config_pos[entry.name] = sys.position(entry)
  end
end

local function quoted(e)
  return e and ("'" .. e .. "'") or "nil"
end

-- "connection 'a.y' -> 'b.x'": connection c (src, tgt) in messages, made
-- only when an error needs it.
local function what_of(c)
  return string.format("connection %s -> %s", quoted(c.src), quoted(c.tgt))
end

-- Splits "block.port" (names hold no dots) into block and port; a bare
-- name is an iblock's.
local function split_endpoint(ep)
  if ep == nil then return nil, nil end
  local b, p = ep:match("^(.*)%.([^%.]+)$")
  if b then return b, p end
  return ep, nil
end

local function port_type(p, dir)
  if dir == "out" then return cstr(p.out_type ~= nil and p.out_type.name or nil), tonumber(p.out_len) end
  return cstr(p.in_type ~= nil and p.in_type.name or nil), tonumber(p.in_len)
end

-- The port `pname` of block `bname` with direction dir ("out"/"in");
-- `c` is the connection, named and placed in errors (what_of, conn_place).
local function get_port(sys, bname, pname, dir, c)
  local b = sys.blocks[bname] or C.ubx_block_get(sys.node, bname)
  if b == nil then raise(conn_place(sys, c), "%s: unknown block '%s'", what_of(c), bname) end
  local p = C.ubx_port_get(b, pname)
  if p == nil then
    raise(conn_place(sys, c), "%s: %s has no port '%s' (ports: %s)", what_of(c), label_of(b), pname, port_names(b))
  end
  if (dir == "out" and p.out_type == nil) or (dir == "in" and p.in_type == nil) then
    raise(conn_place(sys, c), "%s: port '%s.%s' is not an %s", what_of(c), bname, pname,
          dir == "out" and "output" or "input")
  end
  return p
end

-- The existing iblock `name` as an end of connection c.
local function get_iblock(sys, name, c)
  local ib = sys.blocks[name] or C.ubx_block_get(sys.node, name)
  if ib == nil then raise(conn_place(sys, c), "%s: unknown block '%s'", what_of(c), name) end
  if ib.kind ~= UBX_BLOCK_IBLOCK then raise(conn_place(sys, c), "%s: %s is not an iblock", what_of(c), label_of(ib)) end
  return ib
end

-- config[key] = v unless the connection sets key or the iblock lacks it.
local function set_default(config, ib, key, v)
  if config[key] == nil and C.ubx_config_get(ib, key) ~= nil then config[key] = v end
end

-- The config table of the connection being made (see connection_iblock).
local iblock_config = table_new(0, 8)

-- Creates and configures the iblock of connection c; the configs derived
-- from the port (type_name, data_len, ...) are used where the connection's
-- own config and the block's proto leave them open.
local function connection_iblock(sys, c, name, port, dir, endpoint)
  local ib = create_block(sys, c.type or DEFAULT_CONNECTION, name, declared(sys, c, c))
  if ib.kind ~= UBX_BLOCK_IBLOCK then raise(conn_place(sys, c), "connection: %s is not an iblock", label_of(ib)) end
  local tname, len = port_type(port, dir)
  -- One table for every connection, emptied first: the configuring takes
  -- what it needs out of it (values are copied into the core).
  local config = iblock_config
  for k in pairs(config) do config[k] = nil end
  for k, v in pairs(c.config or {}) do config[k] = v end
  -- ubx/mqueue escapes the id into the queue name, so "sub/b.out" is fine.
  set_default(config, ib, "type_name", tname)
  set_default(config, ib, "data_len", len)
  set_default(config, ib, "mq_id", endpoint)
  local bl = C.ubx_config_get(ib, "buffer_len")
  if bl ~= nil and bl.min >= 1 and config.buffer_len == nil then config.buffer_len = 1 end
  apply_configs(sys, ib, config, "connection", c.src or c.tgt, c.tgt)
  return ib
end

-- Runs a core connect call; raises its failure as connection c's.
local function connect(sys, c, fn, ...)
  local rc = fn(...)
  if rc ~= 0 then raise(conn_place(sys, c), "%s: %s", what_of(c), core.why(sys.node, rc)) end
end

-- A connection with one port end (block bname, port pname, direction dir,
-- written `endpoint`): the other end is the existing iblock `other`, or
-- without one a new iblock of the connection's type.
local function connect_one(sys, c, bname, pname, dir, endpoint, other)
  local p = get_port(sys, bname, pname, dir, c)
  local ib
  if other then
    ib = get_iblock(sys, other, c)
  elseif c.type then
    local name = dir == "out" and (endpoint .. "->" .. c.type) or (c.type .. "->" .. endpoint)
    ib = connection_iblock(sys, c, name, p, dir, endpoint)
  else
    raise(conn_place(sys, c), "%s: a connection with one end needs an iblock `type`", what_of(c))
  end
  connect(sys, c, dir == "out" and C.ubx_port_connect_out or C.ubx_port_connect_in, p, ib)
end

-- Makes every connection of the model.
function S.connect(sys)
  for _, c in ipairs(sys.flat.connections or {}) do
    local src, tgt = endpoint_name(sys, c.src), endpoint_name(sys, c.tgt)
    -- an absent end as nil: a copy only for a connection that has one
    if src == nil or tgt == nil then c = { src = src, tgt = tgt, type = c.type, config = c.config } end
    local sb, sp = split_endpoint(src)
    local tb, tp = split_endpoint(tgt)
    if sp and tp then
      local out = get_port(sys, sb, sp, "out", c)
      local inp = get_port(sys, tb, tp, "in", c)
      local ot, ol = port_type(out, "out")
      local it, il = port_type(inp, "in")
      if ot ~= it or ol ~= il then
        raise(conn_place(sys, c), "%s: '%s' is %s[%d] but '%s' is %s[%d]", what_of(c), c.src, ot, ol, c.tgt, it, il)
      end
      local ib = connection_iblock(sys, c, c.src .. "->" .. c.tgt, out, "out", c.src)
      connect(sys, c, C.ubx_ports_connect, out, inp, ib)
    elseif sp then
      connect_one(sys, c, sb, sp, "out", c.src, tb)
    elseif tp then
      connect_one(sys, c, tb, tp, "in", c.tgt, sb)
    else
      raise(conn_place(sys, c), "%s: at least one end must be a port (block.port)", what_of(c))
    end
  end
end

-- Where a block was declared (a connection's iblock: the connection).
local function block_where(sys, b)
  local name = ffi.string(b.name)
  return place_of(sys, name, sys.where[name])
end

-- Checks that every required config (min >= 1) of every block is set:
-- -validate does not init, so this is where a missing one shows.
function S.check_required(sys)
  for _, b in ipairs(sys.created) do
    for i = 0, tonumber(b.num_configs) - 1 do
      local cfg = b.configs[i]
      if cfg.min >= 1 and cfg.value.len == 0 then
        raise(block_where(sys, b), "%s: required config '%s' is not set", label_of(b), ffi.string(cfg.name))
      end
    end
  end
end

local function is_active(b)
  return bit.band(b.attrs, UBX_BLOCK_ATTR_ACTIVE) ~= 0
end

-- The blocks in start order: iblocks, passive cblocks, active cblocks;
-- each group in creation order.
local function start_order(sys)
  local groups = { {}, {}, {} }
  for _, b in ipairs(sys.created) do
    local g = (b.kind == UBX_BLOCK_IBLOCK) and 1 or (is_active(b) and 3 or 2)
    groups[g][#groups[g] + 1] = b
  end
  local order = {}
  for _, g in ipairs(groups) do
    for _, b in ipairs(g) do order[#order + 1] = b end
  end
  return order
end

-- Why the init or start of b failed: the node's detail (the first error
-- the block logged in its hook) without its "NAME: PHASE failed: " lead.
local function hook_why(sys, b, rc, phase)
  local why = core.why(sys.node, rc)
  local name = ffi.string(b.name) .. ": "
  if why:sub(1, #name) == name then why = why:sub(#name + 1) end
  local lead = phase .. " failed: "
  if why:sub(1, #lead) == lead then why = why:sub(#lead + 1) end
  return why
end

-- Where the failure of block b is reported: where the value of the config
-- it is about (ubx_node_last_error_config) was written, when the model set
-- one, else where b was declared.
local function failure_where(sys, b)
  local key = core.last_error_config(sys.node)
  local at = key ~= "" and sys.config_pos[ffi.string(b.name)]
  local pos = at and at[key]
  if pos and pos.file ~= nil and sys.where_of then return sys.where_of(pos) end
  return block_where(sys, b)
end

-- Initialises every block (iblocks first).
function S.init(sys)
  S.check_required(sys)
  for _, b in ipairs(start_order(sys)) do
    -- The hook's reason is in the block's log (printed after the error).
    local rc = C.ubx_block_init(b)
    if rc ~= 0 then raise(failure_where(sys, b), "%s: init failed: %s", label_of(b), hook_why(sys, b, rc, "init")) end
  end
end

-- Stops the started blocks, the last started (the active ones) first.
function S.stop(sys)
  for i = #sys.started, 1, -1 do
    C.ubx_block_stop(sys.started[i])
  end
  sys.started = {}
end

-- Starts passive blocks first, active ones last. If one fails, the blocks
-- already started are stopped again before the error is raised.
function S.start(sys)
  for _, b in ipairs(start_order(sys)) do
    local rc = C.ubx_block_start(b)
    if rc ~= 0 then
      local where, why = failure_where(sys, b), hook_why(sys, b, rc, "start")
      S.stop(sys)
      raise(where, "%s: start failed: %s", label_of(b), why)
    end
    sys.started[#sys.started + 1] = b
  end
end

return S
