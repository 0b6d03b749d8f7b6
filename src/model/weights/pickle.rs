//! The subset of Python's pickle that `torch.save` writes (protocol 2, plus the few protocol
//! 3–4 opcodes of newer writers), run on an explicit allow-list of globals.
//!
//! This is not an unpickler: nothing is ever called. The only globals a pickle may name are
//! `collections.OrderedDict`, `torch._utils._rebuild_tensor_v2`,
//! `torch._utils._rebuild_parameter` and the `torch.*Storage` types; any other global (such as
//! `os.system`, or `torch._tensor._rebuild_from_type_v2`, which would need a tensor subclass)
//! is refused by name. `REDUCE` on an allowed global builds a plain value (a dict, a tensor
//! reference); a storage is only a reference to an archive entry (`BINPERSID`), checked and
//! read later by the `.pth` reader.
//!
//! Values live in one arena and containers hold indices, so fetching a value from the memo
//! shares it instead of copying it, and nothing here recurses over values: a self-doubling
//! memo or a pickle nested a million deep costs linear time and memory, bounded by
//! [`limits::PICKLE_MAX_OBJECTS`], [`limits::PICKLE_MAX_MEMO`] and [`limits::PICKLE_MAX_DEPTH`].

use crate::formats::Cursor;
use crate::limits;
use std::collections::HashMap;

/// A torch storage type: the element type of a storage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum StorageType {
    Float,
    Double,
    Half,
    BFloat16,
    Long,
    Int,
    Short,
    Byte,
    Bool,
}

impl StorageType {
    fn from_name(name: &str) -> Option<StorageType> {
        Some(match name {
            "FloatStorage" => StorageType::Float,
            "DoubleStorage" => StorageType::Double,
            "HalfStorage" => StorageType::Half,
            "BFloat16Storage" => StorageType::BFloat16,
            "LongStorage" => StorageType::Long,
            "IntStorage" => StorageType::Int,
            "ShortStorage" => StorageType::Short,
            "ByteStorage" => StorageType::Byte,
            "BoolStorage" => StorageType::Bool,
            _ => return None,
        })
    }

    /// Bytes per element.
    pub(crate) fn size(self) -> u64 {
        match self {
            StorageType::Byte | StorageType::Bool => 1,
            StorageType::Half | StorageType::BFloat16 | StorageType::Short => 2,
            StorageType::Float | StorageType::Int => 4,
            StorageType::Double | StorageType::Long => 8,
        }
    }
}

/// An allowed global.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Global {
    OrderedDict,
    RebuildTensorV2,
    RebuildParameter,
    Storage(StorageType),
}

/// The allowed globals, as `module.name`, for error messages.
const ALLOWED: &str = "collections.OrderedDict, torch._utils._rebuild_tensor_v2, \
                       torch._utils._rebuild_parameter, torch.{Float,Double,Half,BFloat16,Long,\
                       Int,Short,Byte,Bool}Storage";

fn global(module: &str, name: &str) -> Result<Global, String> {
    let g = match (module, name) {
        ("collections", "OrderedDict") => Some(Global::OrderedDict),
        ("torch._utils", "_rebuild_tensor_v2") => Some(Global::RebuildTensorV2),
        ("torch._utils", "_rebuild_parameter") => Some(Global::RebuildParameter),
        ("torch", storage) => StorageType::from_name(storage).map(Global::Storage),
        _ => None,
    };
    g.ok_or_else(|| format!("pickle global `{module}.{name}` is not allowed (allowed: {ALLOWED})"))
}

/// A storage reference: `('storage', torch.FloatStorage, key, location, numel)`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Storage {
    pub dtype: StorageType,
    /// The storage's archive entry is `<prefix>/data/<key>`.
    pub key: String,
    /// Elements the storage holds.
    pub numel: u64,
}

/// A tensor: a strided view of a storage (`_rebuild_tensor_v2`'s arguments).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TensorRef {
    pub storage: Storage,
    pub offset: u64,
    pub shape: Vec<u64>,
    pub stride: Vec<u64>,
}

/// Index of a value in the arena.
pub(crate) type Id = usize;

/// A pickled value.
#[derive(Clone, Debug)]
pub(crate) enum Value {
    None,
    Bool,
    Int(i64),
    Float,
    Str(String),
    Bytes,
    Tuple(Vec<Id>),
    List(Vec<Id>),
    /// Items in insertion order (a dict or an `OrderedDict`).
    Dict(Vec<(Id, Id)>),
    Global(Global),
    Storage(Storage),
    Tensor(TensorRef),
}

impl Value {
    /// What kind of value this is, for messages.
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Value::None => "None",
            Value::Bool => "a bool",
            Value::Int(_) => "an int",
            Value::Float => "a float",
            Value::Str(_) => "a string",
            Value::Bytes => "bytes",
            Value::Tuple(_) => "a tuple",
            Value::List(_) => "a list",
            Value::Dict(_) => "a dict",
            Value::Global(_) => "a global",
            Value::Storage(_) => "a storage",
            Value::Tensor(_) => "a tensor",
        }
    }
}

/// A parsed pickle: every value it made and the one it returned.
pub(crate) struct Pickle {
    values: Vec<Value>,
    root: Id,
}

impl Pickle {
    /// The value `id`.
    pub(crate) fn get(&self, id: Id) -> &Value {
        &self.values[id]
    }

    /// The pickle's result.
    pub(crate) fn root(&self) -> Id {
        self.root
    }

    /// Runs the pickle `bytes`. Errors are messages naming the opcode offset; limit breaches
    /// are [`crate::Error::Limit`] about `input`.
    pub(crate) fn parse(bytes: &[u8], input: &str) -> crate::Result<Pickle> {
        let mut m = Machine {
            input,
            c: Cursor::new(bytes),
            values: Vec::new(),
            stack: Vec::new(),
            marks: Vec::new(),
            memo: HashMap::new(),
            spent: 0,
        };
        match m.run() {
            Ok(root) => Ok(Pickle {
                values: m.values,
                root,
            }),
            Err(Fail::Limit(e)) => Err(e),
            Err(Fail::Msg(msg)) => Err(crate::Error::Invalid(format!("pickle: {msg}"))),
        }
    }
}

enum Fail {
    Limit(crate::Error),
    Msg(String),
}

impl From<String> for Fail {
    fn from(m: String) -> Self {
        Fail::Msg(m)
    }
}

impl From<&str> for Fail {
    fn from(m: &str) -> Self {
        Fail::Msg(m.to_string())
    }
}

type Step<T> = std::result::Result<T, Fail>;

struct Machine<'a> {
    input: &'a str,
    c: Cursor<'a>,
    values: Vec<Value>,
    stack: Vec<Id>,
    marks: Vec<usize>,
    memo: HashMap<u64, Id>,
    /// Values made, fetched or stored so far (the [`limits::PICKLE_MAX_OBJECTS`] budget).
    spent: u64,
}

impl Machine<'_> {
    fn charge(&mut self, n: u64) -> Step<()> {
        self.spent = self.spent.saturating_add(n);
        limits::check(
            "PICKLE_MAX_OBJECTS",
            limits::PICKLE_MAX_OBJECTS,
            "the number of pickle values made, fetched or stored",
            self.input,
            self.spent,
        )
        .map_err(Fail::Limit)
    }

    fn push_new(&mut self, v: Value) -> Step<()> {
        let slots = match &v {
            Value::Tuple(items) | Value::List(items) => items.len() as u64,
            Value::Dict(items) => 2 * items.len() as u64,
            _ => 0,
        };
        self.charge(1 + slots)?;
        self.values.push(v);
        self.stack.push(self.values.len() - 1);
        Ok(())
    }

    fn push_id(&mut self, id: Id) -> Step<()> {
        self.charge(1)?;
        self.stack.push(id);
        Ok(())
    }

    fn pop(&mut self) -> Step<Id> {
        let floor = self.marks.last().copied().unwrap_or(0);
        if self.stack.len() <= floor {
            return Err("stack underflow".into());
        }
        self.stack.pop().ok_or_else(|| "stack underflow".into())
    }

    /// The top of the stack above the last MARK (items below a MARK are out of reach until
    /// it is popped, as in Python's unpickler).
    fn top(&self) -> Step<Id> {
        let floor = self.marks.last().copied().unwrap_or(0);
        if self.stack.len() <= floor {
            return Err("empty stack".into());
        }
        self.stack
            .last()
            .copied()
            .ok_or_else(|| "empty stack".into())
    }

    fn pop_mark(&mut self) -> Step<Vec<Id>> {
        let mark = self.marks.pop().ok_or("no MARK on the stack")?;
        Ok(self.stack.split_off(mark))
    }

    fn str_of(&self, id: Id, what: &str) -> Step<String> {
        match &self.values[id] {
            Value::Str(s) => Ok(s.clone()),
            other => Err(format!("{what} is {}, expected a string", other.kind()).into()),
        }
    }

    fn uint_of(&self, id: Id, what: &str) -> Step<u64> {
        match self.values[id] {
            Value::Int(i) if i >= 0 => Ok(i as u64),
            Value::Int(i) => Err(format!("{what} is {i}, expected a non-negative int").into()),
            ref other => Err(format!("{what} is {}, expected an int", other.kind()).into()),
        }
    }

    fn uints_of(&self, id: Id, what: &str) -> Step<Vec<u64>> {
        match &self.values[id] {
            Value::Tuple(items) => items
                .iter()
                .enumerate()
                .map(|(i, &item)| self.uint_of(item, &format!("{what}[{i}]")))
                .collect(),
            other => Err(format!("{what} is {}, expected a tuple", other.kind()).into()),
        }
    }

    fn memo_put(&mut self, index: u64) -> Step<()> {
        let top = self.top()?;
        if !self.memo.contains_key(&index) {
            limits::check(
                "PICKLE_MAX_MEMO",
                limits::PICKLE_MAX_MEMO,
                "the number of pickle memo entries",
                self.input,
                self.memo.len() as u64 + 1,
            )
            .map_err(Fail::Limit)?;
        }
        self.memo.insert(index, top);
        Ok(())
    }

    fn memo_get(&mut self, index: u64) -> Step<()> {
        let id = *self
            .memo
            .get(&index)
            .ok_or_else(|| format!("memo entry {index} was never stored"))?;
        self.push_id(id)
    }

    fn text(&mut self, len: u64, what: &str) -> Step<()> {
        let bytes = self.c.take(len, what)?;
        let s = std::str::from_utf8(bytes).map_err(|_| format!("{what} is not UTF-8"))?;
        self.push_new(Value::Str(s.to_string()))
    }

    fn bytes(&mut self, len: u64, what: &str) -> Step<()> {
        self.c.take(len, what)?;
        self.push_new(Value::Bytes)
    }

    fn line(&mut self, what: &str) -> Step<String> {
        let mut out = Vec::new();
        loop {
            match self.c.u8(what)? {
                b'\n' => break,
                b => out.push(b),
            }
        }
        String::from_utf8(out).map_err(|_| format!("{what} is not UTF-8").into())
    }

    fn tuple(&mut self, n: usize) -> Step<()> {
        let mut items = Vec::with_capacity(n);
        for _ in 0..n {
            items.push(self.pop()?);
        }
        items.reverse();
        self.push_new(Value::Tuple(items))
    }

    /// Stores `items` (key, value, key, value, …) into the dict `dict`.
    fn set_items(&mut self, dict: Id, items: Vec<Id>) -> Step<()> {
        if !items.len().is_multiple_of(2) {
            return Err("SETITEMS with an odd number of items".into());
        }
        self.charge(items.len() as u64)?;
        match &mut self.values[dict] {
            Value::Dict(pairs) => {
                pairs.extend(items.chunks_exact(2).map(|kv| (kv[0], kv[1])));
                Ok(())
            }
            other => Err(format!("SETITEM(S) on {}, expected a dict", other.kind()).into()),
        }
    }

    fn append(&mut self, list: Id, items: Vec<Id>) -> Step<()> {
        self.charge(items.len() as u64)?;
        match &mut self.values[list] {
            Value::List(v) => {
                v.extend(items);
                Ok(())
            }
            other => Err(format!("APPEND(S) on {}, expected a list", other.kind()).into()),
        }
    }

    /// `REDUCE`: calls an allowed global, which only ever builds a plain value.
    fn reduce(&mut self) -> Step<()> {
        let args = self.pop()?;
        let callable = self.pop()?;
        let Value::Tuple(args) = self.values[args].clone() else {
            return Err("REDUCE arguments are not a tuple".into());
        };
        let g = match &self.values[callable] {
            Value::Global(g) => *g,
            other => return Err(format!("REDUCE on {}, expected a global", other.kind()).into()),
        };
        match g {
            Global::OrderedDict => {
                if !args.is_empty() {
                    return Err("OrderedDict called with arguments".into());
                }
                self.push_new(Value::Dict(Vec::new()))
            }
            Global::RebuildParameter => {
                // (data, requires_grad, backward_hooks): the parameter is its data.
                if args.len() != 3 {
                    return Err(format!(
                        "_rebuild_parameter takes 3 arguments, got {}",
                        args.len()
                    )
                    .into());
                }
                match self.values[args[0]] {
                    Value::Tensor(_) => self.push_id(args[0]),
                    ref other => Err(format!(
                        "_rebuild_parameter of {}, expected a tensor",
                        other.kind()
                    )
                    .into()),
                }
            }
            Global::RebuildTensorV2 => {
                // (storage, storage_offset, size, stride, requires_grad, backward_hooks
                // [, metadata]).
                if !(6..=7).contains(&args.len()) {
                    return Err(format!(
                        "_rebuild_tensor_v2 takes 6 or 7 arguments, got {}",
                        args.len()
                    )
                    .into());
                }
                let storage = match &self.values[args[0]] {
                    Value::Storage(s) => s.clone(),
                    other => {
                        return Err(format!(
                            "_rebuild_tensor_v2 of {}, expected a storage",
                            other.kind()
                        )
                        .into());
                    }
                };
                let offset = self.uint_of(args[1], "the storage offset")?;
                let shape = self.uints_of(args[2], "the size")?;
                let stride = self.uints_of(args[3], "the stride")?;
                if shape.len() != stride.len() {
                    return Err(
                        format!("size {shape:?} and stride {stride:?} differ in length").into(),
                    );
                }
                if !matches!(self.values[args[4]], Value::Bool) {
                    return Err("requires_grad is not a bool".into());
                }
                if !matches!(&self.values[args[5]], Value::Dict(hooks) if hooks.is_empty()) {
                    return Err("backward hooks are not an empty OrderedDict".into());
                }
                self.push_new(Value::Tensor(TensorRef {
                    storage,
                    offset,
                    shape,
                    stride,
                }))
            }
            Global::Storage(_) => Err("a storage type cannot be called".into()),
        }
    }

    /// `BINPERSID`: `('storage', storage_type, key, location, numel)`.
    fn persistent_id(&mut self) -> Step<()> {
        let pid = self.pop()?;
        let Value::Tuple(items) = self.values[pid].clone() else {
            return Err("a persistent id that is not a tuple".into());
        };
        if items.len() != 5 {
            return Err(format!(
                "a storage persistent id has 5 fields ('storage', type, key, location, numel), \
                 this one has {}",
                items.len()
            )
            .into());
        }
        if self.str_of(items[0], "the persistent id's kind")? != "storage" {
            return Err("a persistent id that is not a storage".into());
        }
        let dtype = match self.values[items[1]] {
            Value::Global(Global::Storage(t)) => t,
            ref other => {
                return Err(format!("a storage type that is {}", other.kind()).into());
            }
        };
        let key = self.str_of(items[2], "the storage key")?;
        self.str_of(items[3], "the storage location")?;
        let numel = self.uint_of(items[4], "the storage size")?;
        self.push_new(Value::Storage(Storage { dtype, key, numel }))
    }

    fn run(&mut self) -> Step<Id> {
        loop {
            let at = self.c.pos();
            let op = self
                .c
                .u8("opcode")
                .map_err(|_| "the pickle ends without STOP")?;
            self.op(op).map_err(|f| match f {
                Fail::Msg(m) => Fail::Msg(format!("opcode 0x{op:02x} at byte {at}: {m}")),
                limit => limit,
            })?;
            if op == b'.' {
                return self
                    .stack
                    .pop()
                    .ok_or_else(|| "STOP on an empty stack".into());
            }
        }
    }

    fn op(&mut self, op: u8) -> Step<()> {
        match op {
            // PROTO, FRAME
            0x80 => {
                let v = self.c.u8("protocol")?;
                if v > 5 {
                    return Err(format!("protocol {v} is not supported").into());
                }
            }
            0x95 => {
                self.c.u64("frame length")?;
            }
            // STOP (handled by the caller)
            b'.' => {}
            // MARK, POP, POP_MARK, DUP
            b'(' => {
                self.marks.push(self.stack.len());
                limits::check(
                    "PICKLE_MAX_DEPTH",
                    limits::PICKLE_MAX_DEPTH,
                    "the pickle nesting depth (open MARKs)",
                    self.input,
                    self.marks.len() as u64,
                )
                .map_err(Fail::Limit)?;
            }
            b'0' => {
                self.pop()?;
            }
            b'1' => {
                self.pop_mark()?;
            }
            b'2' => {
                let top = self.top()?;
                self.push_id(top)?;
            }
            // NONE, NEWTRUE, NEWFALSE
            b'N' => self.push_new(Value::None)?,
            0x88 | 0x89 => self.push_new(Value::Bool)?,
            // BININT, BININT1, BININT2, LONG1
            b'J' => {
                let v = i32::from_le_bytes(self.c.array("BININT")?);
                self.push_new(Value::Int(v.into()))?
            }
            b'K' => {
                let v = self.c.u8("BININT1")?;
                self.push_new(Value::Int(v.into()))?
            }
            b'M' => {
                let v = self.c.u16("BININT2")?;
                self.push_new(Value::Int(v.into()))?
            }
            0x8a => {
                let n = self.c.u8("LONG1 length")?;
                if n > 8 {
                    return Err(format!("a {n}-byte integer is too large").into());
                }
                let bytes = self.c.take(n.into(), "LONG1")?;
                let mut buf = [0u8; 8];
                buf[..bytes.len()].copy_from_slice(bytes);
                let shift = 64 - 8 * u32::from(n);
                let v = if n == 0 {
                    0
                } else {
                    (i64::from_le_bytes(buf) << shift) >> shift
                };
                self.push_new(Value::Int(v))?
            }
            // BINFLOAT (big-endian)
            b'G' => {
                self.c.take(8, "BINFLOAT")?;
                self.push_new(Value::Float)?
            }
            // BINUNICODE, SHORT_BINUNICODE, BINUNICODE8
            b'X' => {
                let n = self.c.u32("string length")?;
                self.text(n.into(), "a string")?
            }
            0x8c => {
                let n = self.c.u8("string length")?;
                self.text(n.into(), "a string")?
            }
            0x8d => {
                let n = self.c.u64("string length")?;
                self.text(n, "a string")?
            }
            // BINBYTES, SHORT_BINBYTES, BINBYTES8
            b'B' => {
                let n = self.c.u32("bytes length")?;
                self.bytes(n.into(), "bytes")?
            }
            b'C' => {
                let n = self.c.u8("bytes length")?;
                self.bytes(n.into(), "bytes")?
            }
            0x8e => {
                let n = self.c.u64("bytes length")?;
                self.bytes(n, "bytes")?
            }
            // EMPTY_TUPLE, TUPLE1, TUPLE2, TUPLE3, TUPLE
            b')' => self.push_new(Value::Tuple(Vec::new()))?,
            0x85 => self.tuple(1)?,
            0x86 => self.tuple(2)?,
            0x87 => self.tuple(3)?,
            b't' => {
                let items = self.pop_mark()?;
                self.push_new(Value::Tuple(items))?
            }
            // EMPTY_LIST, LIST, APPEND, APPENDS
            b']' => self.push_new(Value::List(Vec::new()))?,
            b'l' => {
                let items = self.pop_mark()?;
                self.push_new(Value::List(items))?
            }
            b'a' => {
                let item = self.pop()?;
                let list = self.top()?;
                self.append(list, vec![item])?
            }
            b'e' => {
                let items = self.pop_mark()?;
                let list = self.top()?;
                self.append(list, items)?
            }
            // EMPTY_DICT, DICT, SETITEM, SETITEMS
            b'}' => self.push_new(Value::Dict(Vec::new()))?,
            b'd' => {
                let items = self.pop_mark()?;
                self.push_new(Value::Dict(Vec::new()))?;
                let dict = self.top()?;
                self.set_items(dict, items)?
            }
            b's' => {
                let value = self.pop()?;
                let key = self.pop()?;
                let dict = self.top()?;
                self.set_items(dict, vec![key, value])?
            }
            b'u' => {
                let items = self.pop_mark()?;
                let dict = self.top()?;
                self.set_items(dict, items)?
            }
            // BINPUT, LONG_BINPUT, MEMOIZE, BINGET, LONG_BINGET
            b'q' => {
                let i = self.c.u8("memo index")?;
                self.memo_put(i.into())?
            }
            b'r' => {
                let i = self.c.u32("memo index")?;
                self.memo_put(i.into())?
            }
            0x94 => {
                let i = self.memo.len() as u64;
                self.memo_put(i)?
            }
            b'h' => {
                let i = self.c.u8("memo index")?;
                self.memo_get(i.into())?
            }
            b'j' => {
                let i = self.c.u32("memo index")?;
                self.memo_get(i.into())?
            }
            // GLOBAL, STACK_GLOBAL
            b'c' => {
                let module = self.line("the global's module")?;
                let name = self.line("the global's name")?;
                let g = global(&module, &name)?;
                self.push_new(Value::Global(g))?
            }
            0x93 => {
                let name = self.pop()?;
                let module = self.pop()?;
                let (module, name) = (
                    self.str_of(module, "the global's module")?,
                    self.str_of(name, "the global's name")?,
                );
                let g = global(&module, &name)?;
                self.push_new(Value::Global(g))?
            }
            // REDUCE, BUILD, BINPERSID
            b'R' => self.reduce()?,
            b'b' => {
                // The state an OrderedDict carries (a state dict's `_metadata`) is not needed.
                let _state = self.pop()?;
                let target = self.top()?;
                if !matches!(self.values[target], Value::Dict(_)) {
                    return Err(format!(
                        "BUILD on {}, expected an OrderedDict",
                        self.values[target].kind()
                    )
                    .into());
                }
            }
            b'Q' => self.persistent_id()?,
            other => {
                return Err(
                    format!("opcode 0x{other:02x} is not part of what torch.save writes").into(),
                );
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(bytes: &[u8]) -> crate::Result<Pickle> {
        Pickle::parse(bytes, "test")
    }

    #[test]
    fn a_small_state_dict() {
        // Hand-assembled: {'w': _rebuild_tensor_v2(('storage', torch.FloatStorage, '0',
        // 'cpu', 6), 0, (2, 3), (3, 1), False, OrderedDict())}
        let mut p =
            b"\x80\x02}q\x00X\x01\x00\x00\x00wq\x01ctorch._utils\n_rebuild_tensor_v2\nq\x02("
                .to_vec();
        p.extend(b"(X\x07\x00\x00\x00storagectorch\nFloatStorage\nX\x01\x00\x00\x000X\x03\x00\x00\x00cpuK\x06tQ");
        p.extend(b"K\x00K\x02K\x03\x86K\x03K\x01\x86\x89ccollections\nOrderedDict\n)RtRs.");
        let pk = run(&p).unwrap();
        let Value::Dict(items) = pk.get(pk.root()) else {
            panic!("not a dict")
        };
        assert_eq!(items.len(), 1);
        let Value::Tensor(t) = pk.get(items[0].1) else {
            panic!("not a tensor")
        };
        assert_eq!(t.shape, vec![2, 3]);
        assert_eq!(t.stride, vec![3, 1]);
        assert_eq!(t.storage.key, "0");
        assert_eq!(t.storage.numel, 6);
        assert_eq!(t.storage.dtype, StorageType::Float);
    }

    #[test]
    fn foreign_globals_are_refused_by_name() {
        let e = run(b"\x80\x02cposix\nsystem\nX\x02\x00\x00\x00ls\x85R.")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("`posix.system` is not allowed"), "{e}");
        let e = run(b"\x80\x02ctorch._tensor\n_rebuild_from_type_v2\n.")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("`torch._tensor._rebuild_from_type_v2`"), "{e}");
    }

    #[test]
    fn deep_marks_and_memo_doubling_are_bounded() {
        let deep = vec![b'('; 1_000_000];
        let e = run(&deep).err().unwrap();
        assert!(
            matches!(
                &e,
                crate::Error::Limit {
                    name: "PICKLE_MAX_DEPTH",
                    ..
                }
            ),
            "{e}"
        );
        // A tuple of itself twice, memoised, 10^6 times: 2^(10^6) values if copied.
        let mut p = b"\x80\x02)q\x00".to_vec();
        for _ in 0..1_000_000 {
            p.extend(b"h\x00h\x00\x86q\x00");
        }
        p.push(b'.');
        let e = run(&p).err().unwrap();
        assert!(
            matches!(
                &e,
                crate::Error::Limit {
                    name: "PICKLE_MAX_OBJECTS",
                    ..
                }
            ),
            "{e}"
        );
        // The same doubling 30 times is fine: shared, not copied.
        let mut p = b"\x80\x02)q\x00".to_vec();
        for _ in 0..30 {
            p.extend(b"h\x00h\x00\x86q\x00");
        }
        p.push(b'.');
        assert!(run(&p).is_ok());
    }

    #[test]
    fn short_storage_tuples_and_truncation_are_errors() {
        let e = run(b"\x80\x02(X\x07\x00\x00\x00storagectorch\nFloatStorage\ntQ.")
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("5 fields"), "{e}");
        assert!(run(b"\x80\x02X\xff\xff\xff\xff").is_err());
        assert!(run(b"\x80\x02}").is_err());
        assert!(run(b"").is_err());
    }
}
