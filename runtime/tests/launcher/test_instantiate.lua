-- test_instantiate.lua: the instantiation layer (ubx/system.lua and
-- ubx/value.lua) against the real core and standard modules, with no
-- blockdiagram check in front of it: flat models that bd.check would refuse
-- must be refused here too, with the element named, and valid ones must
-- give the configs, connections and life cycle the launcher promises.
-- Run by CTest with plain luajit: UBX_CDEF, UBX_LIB, UBX_MODULES set and
-- the repository's runtime/lua as argument 1.
package.path = arg[1] .. "/?.lua;" .. arg[1] .. "/?/init.lua;" .. package.path

local ffi = require("ffi")
local core = require("ubx.core")
local system = require("ubx.system")
local C = core.C

local failures, count = 0, 0
local NULL = {}

local function check(cond, what)
  count = count + 1
  if not cond then
    failures = failures + 1
    io.stderr:write("FAIL: " .. what .. "\n")
  end
end

-- A fresh node and instantiation of `flat`; locations are "L:anchor".
local function fresh(flat)
  local nd = assert(core.node_create("test_instantiate"))
  local sys = system.new(nd, flat, {
    locate = function(_, _, name, key) return "L:" .. tostring(name) .. (key and ("/" .. key) or "") end,
    null = NULL,
  })
  return nd, sys
end

-- Runs the phases on `flat`; returns nil or the user error message.
local function run(flat, phases)
  local nd, sys = fresh(flat)
  local ok, err = pcall(function()
    for _, p in ipairs(phases) do system[p](sys) end
  end)
  local msg
  if not ok then
    local user, m = system.is_error(err)
    if not user then C.ubx_node_destroy(nd) error(err, 0) end
    msg = m
  end
  return msg, nd, sys
end

local BUILD = { "import", "create", "configure", "connect", "check_required" }

-- Expects `flat` to fail in BUILD with a message containing `want`.
local function refuses(name, flat, want)
  local msg, nd = run(flat, BUILD)
  C.ubx_node_destroy(nd)
  check(msg and msg:find(want, 1, true), name .. ": expected an error with '" .. want .. "', got " .. tostring(msg))
end

local function model(t)
  t.version = 1
  t.imports = t.imports or { "stdtypes", "random", "trig", "cconst", "ptrig", "mqueue", "lfds_cyclic" }
  t.blocks = t.blocks or {}
  t.configurations = t.configurations or {}
  t.connections = t.connections or {}
  t.node_configurations = t.node_configurations or {}
  return t
end

local function rnd(name, cfg)
  return { name = name, config = { min_max_config = cfg or { min = 0, max = 9 } } }
end

-- ---- values against types ------------------------------------------------

refuses("unknown struct field", model {
  blocks = { { name = "r", type = "ubx/random" } },
  configurations = { rnd("r", { min = 0, mx = 9 }) },
}, "L:r/min_max_config: block 'r' (ubx/random): config 'min_max_config': unknown field 'mx' of 'struct random_config' (fields: min, max)")

refuses("int out of range", model {
  blocks = { { name = "r", type = "ubx/random" } },
  configurations = { rnd("r", { min = 0, max = 2 ^ 31 }) },
}, "at min_max_config.max: 2147483648 out of range of type 'int'")

refuses("fraction for an int", model {
  blocks = { { name = "r", type = "ubx/random" } },
  configurations = { rnd("r", { min = 0.5, max = 2 }) },
}, "integer expected for type 'int', got 0.5")

refuses("string for a struct", model {
  blocks = { { name = "r", type = "ubx/random" } },
  configurations = { rnd("r", "zero") },
}, "table with the fields of 'struct random_config' expected (min, max), got string \"zero\"")

refuses("number for a char config", model {
  blocks = { { name = "p", type = "ubx/ptrig" } },
  configurations = { { name = "p", config = { sched_policy = 1 } } },
}, "config 'sched_policy': string expected, got number 1")

refuses("too many values", model {
  blocks = { { name = "p", type = "ubx/ptrig" } },
  configurations = { { name = "p", config = { sched_priority = { 1, 2 } } } },
}, "config 'sched_priority': at most 1 values, got 2")

refuses("unresolved block reference", model {
  blocks = { { name = "t", type = "ubx/trig" } },
  configurations = { { name = "t", config = { chain0 = { { b = "#nosuch" } } } } },
}, "config 'chain0': at chain0[1].b: unresolved block reference '#nosuch'")

refuses("block reference not a string", model {
  blocks = { { name = "t", type = "ubx/trig" } },
  configurations = { { name = "t", config = { chain0 = { { b = 3 } } } } },
}, "block reference \"#name\" expected, got number 3")

refuses("unknown node configuration", model {
  blocks = { { name = "r", type = "ubx/random" } },
  configurations = { rnd("r", "&lim") },
}, "config 'min_max_config': unknown node configuration '&lim'")

refuses("node configuration of another type", model {
  blocks = { { name = "r", type = "ubx/random" } },
  node_configurations = { per = { type = "struct ptrig_period", config = { sec = 1, usec = 0 } } },
  configurations = { rnd("r", "&per") },
}, "node configuration 'per' has type 'struct ptrig_period', the config expects 'struct random_config'")

refuses("required config unset", model {
  blocks = { { name = "r", type = "ubx/random" } },
}, "L:r: block 'r' (ubx/random): required config 'min_max_config' is not set")

refuses("unknown config", model {
  blocks = { { name = "r", type = "ubx/random" } },
  configurations = { { name = "r", config = { min_max_config = { min = 0, max = 1 }, seeed = 1 } } },
}, "L:r/seeed: block 'r' (ubx/random): unknown config 'seeed' (configs: loglevel, min_max_config)")

refuses("unknown block type", model {
  blocks = { { name = "x", type = "ubx/nosuch" } },
}, "L:x: block 'x': unknown block type 'ubx/nosuch'")

refuses("unknown module", model { imports = { "stdtypes", "nosuch_module" } }, "L:nosuch_module: unknown module 'nosuch_module'")

-- ---- dynamic configs: set in dependency order, retried when missing ------

do
  local flat = model {
    blocks = { { name = "t", type = "ubx/trig" }, { name = "k", type = "ubx/cconst" }, { name = "r", type = "ubx/random" } },
    configurations = {
      rnd("r"),
      -- value before its type_name/data_len in byte order: still applied after them
      { name = "k", config = { value = { 1.5, 2.5 }, type_name = "double", data_len = 2 } },
      -- chain1 exists only after num_chains; `measure` is obsolete and ignored
      { name = "t", config = { chain1 = { { b = "#r", num_steps = 2, measure = 1 } }, num_chains = 2,
                               chain0 = { { b = "#k", every = 3 } } } },
    },
  }
  local msg, nd = run(flat, BUILD)
  check(msg == nil, "dynamic configs: " .. tostring(msg))
  if not msg then
    local k = C.ubx_block_get(nd, "k")
    local ptr = ffi.new("const void *[1]")
    local n = C.ubx_config_data(k, "value", "double", ptr)
    local v = ffi.cast("const double *", ptr[0])
    check(n == 2 and v[0] == 1.5 and v[1] == 2.5, "cconst value read back")
    local t = C.ubx_block_get(nd, "t")
    n = C.ubx_config_data(t, "chain1", nil, ptr)
    check(n == 1, "chain1 has one entry, got " .. tostring(n))
  end
  C.ubx_node_destroy(nd)
end

refuses("chain1 without num_chains", model {
  blocks = { { name = "t", type = "ubx/trig" }, { name = "r", type = "ubx/random" } },
  configurations = { rnd("r"), { name = "t", config = { chain1 = { { b = "#r" } } } } },
}, "block 't' (ubx/trig): unknown config 'chain1'")

-- ---- connections -----------------------------------------------------------

-- The string value of a char config.
local function char_config(b, name)
  local ptr = ffi.new("const void *[1]")
  local n = C.ubx_config_data(b, name, "char", ptr)
  if n <= 0 then return nil end
  return ffi.string(ptr[0])
end

local function long_config(b, name)
  local ptr = ffi.new("const void *[1]")
  local n = C.ubx_config_data(b, name, "long", ptr)
  if n <= 0 then return nil end
  return tonumber(ffi.cast("const long *", ptr[0])[0])
end

do
  local flat = model {
    blocks = { { name = "a", type = "ubx/random" }, { name = "b", type = "ubx/random" },
               { name = "fifo", type = "ubx/lfds_cyclic" } },
    configurations = { rnd("a"), rnd("b"), { name = "fifo", config = { type_name = "unsigned int" } } },
    connections = {
      { src = "a.rnd", tgt = "b.seed", type = "ubx/lfds_cyclic", config = { buffer_len = 4 } },
      { src = "a.rnd", tgt = NULL, type = "ubx/mqueue", config = {} },
      { src = "b.rnd", tgt = "fifo", config = {} },
      { src = "fifo", tgt = "a.seed", config = {} },
    },
  }
  local msg, nd = run(flat, BUILD)
  check(msg == nil, "connections: " .. tostring(msg))
  if not msg then
    local ib = C.ubx_block_get(nd, "a.rnd->b.seed")
    check(ib ~= nil, "port-to-port iblock named a.rnd->b.seed")
    if ib ~= nil then
      check(char_config(ib, "type_name") == "unsigned int", "lfds type_name from the port")
      check(long_config(ib, "data_len") == 1, "lfds data_len from the port")
      check(long_config(ib, "buffer_len") == 4, "the connection's own buffer_len wins")
    end
    local mq = C.ubx_block_get(nd, "a.rnd->ubx/mqueue")
    check(mq ~= nil, "export iblock named a.rnd->ubx/mqueue")
    if mq ~= nil then
      check(char_config(mq, "mq_id") == "a.rnd", "mq_id defaults to the port")
      check(char_config(mq, "type_name") == "unsigned int", "mqueue type_name from the port")
    end
    local a, b = C.ubx_block_get(nd, "a"), C.ubx_block_get(nd, "b")
    local rnd_a, seed_a = C.ubx_port_get(a, "rnd"), C.ubx_port_get(a, "seed")
    check(tonumber(rnd_a.num_out_iblocks) == 2, "a.rnd writes into two iblocks")
    check(tonumber(seed_a.num_in_iblocks) == 1 and seed_a.in_iblocks[0] == C.ubx_block_get(nd, "fifo"),
          "a.seed reads from the existing iblock fifo")
    check(tonumber(C.ubx_port_get(b, "rnd").num_out_iblocks) == 1, "b.rnd writes into fifo")
  end
  C.ubx_node_destroy(nd)
end

refuses("type mismatch", model {
  imports = { "stdtypes", "random", "ramp_double", "lfds_cyclic" },
  blocks = { { name = "a", type = "ubx/random" }, { name = "r", type = "ubx/ramp_double" } },
  configurations = { rnd("a"), { name = "r", config = { slope = 1 } } },
  connections = { { src = "r.out", tgt = "a.seed", type = "ubx/lfds_cyclic", config = {} } },
}, "connection 'r.out' -> 'a.seed': 'r.out' is double[1] but 'a.seed' is unsigned int[1]")

refuses("unknown port", model {
  blocks = { { name = "a", type = "ubx/random" } },
  configurations = { rnd("a") },
  connections = { { src = "a.out", tgt = "a.seed", type = "ubx/lfds_cyclic", config = {} } },
}, "block 'a' (ubx/random) has no port 'out' (ports: rnd, seed)")

refuses("input as source", model {
  blocks = { { name = "a", type = "ubx/random" } },
  configurations = { rnd("a") },
  connections = { { src = "a.seed", tgt = "a.seed", type = "ubx/lfds_cyclic", config = {} } },
}, "port 'a.seed' is not an output")

refuses("cblock as iblock end", model {
  blocks = { { name = "a", type = "ubx/random" }, { name = "b", type = "ubx/random" } },
  configurations = { rnd("a"), rnd("b") },
  connections = { { src = "a.rnd", tgt = "b", config = {} } },
}, "block 'b' (ubx/random) is not an iblock")

-- ---- life cycle ------------------------------------------------------------

local function state(nd, name)
  return tonumber(C.ubx_block_get(nd, name).state)
end

do
  local flat = model {
    blocks = { { name = "p", type = "ubx/ptrig" }, { name = "t", type = "ubx/trig" }, { name = "r", type = "ubx/random" } },
    configurations = { rnd("r"), { name = "t", config = { chain0 = { { b = "#r" } } } },
      { name = "p", config = { period = { sec = 0, usec = 2000 }, chain0 = { { b = "#t" } } } } },
    connections = { { src = "r.rnd", tgt = NULL, type = "ubx/mqueue", config = { mq_id = "test_instantiate.rnd" } } },
  }
  local msg, nd, sys = run(flat, { "import", "create", "configure", "connect", "init", "start" })
  check(msg == nil, "start: " .. tostring(msg))
  if not msg then
    local order = {}
    for i, b in ipairs(sys.started) do order[i] = ffi.string(b.name) end
    check(table.concat(order, ",") == "r.rnd->ubx/mqueue,t,r,p",
          "start order: iblocks, passive cblocks, active last; got " .. table.concat(order, ","))
    check(state(nd, "p") == C.UBX_STATE_ACTIVE, "ptrig active")
    system.stop(sys)
    check(state(nd, "p") == C.UBX_STATE_INACTIVE and state(nd, "r") == C.UBX_STATE_INACTIVE, "stop: all inactive")
  end
  C.ubx_node_destroy(nd)
end

do
  local flat = model {
    blocks = { { name = "p", type = "ubx/ptrig" }, { name = "t", type = "ubx/trig" }, { name = "r", type = "ubx/random" } },
    configurations = { rnd("r"), { name = "t", config = { chain0 = { { b = "#r" } } } },
      { name = "p", config = { period = { sec = 0, usec = 2000 }, affinity = { 1000 },
                               chain0 = { { b = "#t" } } } } },
  }
  local msg, nd, sys = run(flat, { "import", "create", "configure", "connect", "init", "start" })
  check(msg and msg:find("L:p: block 'p' (ubx/ptrig): start failed: config affinity[1]: CPU 1000 is not on this machine", 1, true),
        "start failure message: " .. tostring(msg))
  check(#sys.started == 0, "start failure: nothing left started")
  check(state(nd, "t") == C.UBX_STATE_INACTIVE and state(nd, "r") == C.UBX_STATE_INACTIVE,
        "start failure: the passive blocks were stopped again")
  C.ubx_node_destroy(nd)
end

-- ---- flattening again with the catalog -------------------------------------

do
  local launcher = require("ubx.launcher")
  local flat = { blocks = { { name = "a", type = "my/filter" }, { name = "t", type = "ubx/trig" } } }
  local function catalog(kind, attrs)
    return { blocks = { { type = "my/filter", kind = kind, attrs = attrs },
                        { type = "ubx/trig", kind = "cblock", attrs = { "trigger" } } } }
  end
  check(not launcher.catalog_changes(flat, catalog("cblock", {})),
        "a passive cblock outside ubx/* is what bd assumes: no second flatten")
  check(not launcher.catalog_changes(flat, { blocks = {} }), "a type the catalog lacks: no second flatten")
  check(launcher.catalog_changes(flat, catalog("iblock", {})), "an iblock outside ubx/*: flattened again")
  check(launcher.catalog_changes(flat, catalog("cblock", { "trigger" })), "a trigger outside ubx/*: flattened again")
  check(launcher.catalog_changes(flat, catalog("cblock", { "active" })), "an active cblock outside ubx/*: flattened again")
end

if failures > 0 then
  io.stderr:write(string.format("%d of %d checks failed\n", failures, count))
  os.exit(1)
end
print(string.format("test_instantiate: %d checks ok", count))
