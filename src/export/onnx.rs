//! An ONNX model written by hand: the few messages of `onnx.proto3` (ModelProto, GraphProto,
//! NodeProto, TensorProto, ValueInfoProto, AttributeProto) in protobuf's wire format
//! (varints and length-delimited fields), for float graphs of the standard operators at opset
//! 17. Field numbers are those of onnx/onnx.proto3.

/// The ONNX IR version written (IR 8 goes with opset 17).
const IR_VERSION: u64 = 8;
/// The default operator set's version.
pub const OPSET: u64 = 17;
/// TensorProto.DataType.
const FLOAT: u64 = 1;
const INT64: u64 = 7;
/// AttributeProto.AttributeType.
const ATTR_FLOAT: u64 = 1;
const ATTR_INT: u64 = 2;
const ATTR_INTS: u64 = 7;

/// A protobuf message being written.
#[derive(Default)]
struct Message(Vec<u8>);

impl Message {
    fn varint(&mut self, mut v: u64) {
        while v >= 0x80 {
            self.0.push((v as u8) | 0x80);
            v >>= 7;
        }
        self.0.push(v as u8);
    }

    fn key(&mut self, field: u32, wire: u8) {
        self.varint(((field as u64) << 3) | wire as u64);
    }

    fn uint(&mut self, field: u32, v: u64) {
        self.key(field, 0);
        self.varint(v);
    }

    fn float(&mut self, field: u32, v: f32) {
        self.key(field, 5);
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    fn bytes(&mut self, field: u32, b: &[u8]) {
        self.key(field, 2);
        self.varint(b.len() as u64);
        self.0.extend_from_slice(b);
    }

    fn string(&mut self, field: u32, s: &str) {
        self.bytes(field, s.as_bytes());
    }

    fn message(&mut self, field: u32, m: Message) {
        self.bytes(field, &m.0);
    }
}

/// A tensor's dimension in a graph input or output: fixed, or named (the batch).
#[derive(Clone, Debug)]
pub enum Dim {
    Fixed(usize),
    Named(&'static str),
}

/// An operator attribute.
pub enum Attr {
    Int(&'static str, i64),
    Ints(&'static str, Vec<i64>),
    Float(&'static str, f32),
}

impl Attr {
    fn encode(&self) -> Message {
        let mut m = Message::default();
        match self {
            Attr::Int(name, v) => {
                m.string(1, name);
                m.uint(3, *v as u64);
                m.uint(20, ATTR_INT);
            }
            Attr::Ints(name, vs) => {
                m.string(1, name);
                for v in vs {
                    m.uint(8, *v as u64);
                }
                m.uint(20, ATTR_INTS);
            }
            Attr::Float(name, v) => {
                m.string(1, name);
                m.float(2, *v);
                m.uint(20, ATTR_FLOAT);
            }
        }
        m
    }
}

/// A float graph under construction: every operator has one output, named in order.
#[derive(Default)]
pub struct Graph {
    nodes: Vec<Message>,
    initializers: Vec<Message>,
    inputs: Vec<Message>,
    outputs: Vec<Message>,
    next: usize,
}

fn value_info(name: &str, dims: &[Dim]) -> Message {
    let mut shape = Message::default();
    for d in dims {
        let mut dim = Message::default();
        match d {
            Dim::Fixed(n) => dim.uint(1, *n as u64),
            Dim::Named(s) => dim.string(2, s),
        }
        shape.message(1, dim);
    }
    let mut tensor = Message::default();
    tensor.uint(1, FLOAT);
    tensor.message(2, shape);
    let mut ty = Message::default();
    ty.message(1, tensor);
    let mut v = Message::default();
    v.string(1, name);
    v.message(2, ty);
    v
}

impl Graph {
    fn fresh(&mut self, hint: &str) -> String {
        self.next += 1;
        format!("{hint}_{}", self.next)
    }

    /// A float graph input.
    pub fn input(&mut self, name: &str, dims: &[Dim]) -> String {
        self.inputs.push(value_info(name, dims));
        name.to_string()
    }

    /// Names `value` as the graph output `name` (through an Identity).
    pub fn output(&mut self, value: &str, name: &str, dims: &[Dim]) {
        self.node("Identity", &[value], name, &[]);
        self.outputs.push(value_info(name, dims));
    }

    /// A float constant of shape `dims` (row-major `data`).
    pub fn constant(&mut self, hint: &str, dims: &[usize], data: &[f32]) -> String {
        assert_eq!(dims.iter().product::<usize>(), data.len(), "{hint}: shape");
        let raw: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.initializer(hint, dims, FLOAT, &raw)
    }

    /// An int64 constant (shapes, axes).
    pub fn ints(&mut self, hint: &str, data: &[i64]) -> String {
        let raw: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.initializer(hint, &[data.len()], INT64, &raw)
    }

    fn initializer(&mut self, hint: &str, dims: &[usize], ty: u64, raw: &[u8]) -> String {
        let name = self.fresh(hint);
        let mut t = Message::default();
        for &d in dims {
            t.uint(1, d as u64);
        }
        t.uint(2, ty);
        t.string(8, &name);
        t.bytes(9, raw);
        self.initializers.push(t);
        name
    }

    /// Operator `op` on `inputs`; returns its output's name.
    pub fn op(&mut self, op: &str, inputs: &[&str], attrs: &[Attr]) -> String {
        let out = self.fresh(op);
        self.node(op, inputs, &out, attrs);
        out
    }

    fn node(&mut self, op: &str, inputs: &[&str], out: &str, attrs: &[Attr]) {
        let mut n = Message::default();
        for i in inputs {
            n.string(1, i);
        }
        n.string(2, out);
        n.string(3, out);
        n.string(4, op);
        for a in attrs {
            n.message(5, a.encode());
        }
        self.nodes.push(n);
    }

    /// The serialised ModelProto of this graph, named `name`, with `doc` as its documentation.
    pub fn encode(self, name: &str, doc: &str) -> Vec<u8> {
        let mut g = Message::default();
        for n in self.nodes {
            g.message(1, n);
        }
        g.string(2, name);
        for t in self.initializers {
            g.message(5, t);
        }
        g.string(10, doc);
        for i in self.inputs {
            g.message(11, i);
        }
        for o in self.outputs {
            g.message(12, o);
        }
        let mut opset = Message::default();
        opset.string(1, "");
        opset.uint(2, OPSET);
        let mut m = Message::default();
        m.uint(1, IR_VERSION);
        m.string(2, "xnav");
        m.string(3, env!("CARGO_PKG_VERSION"));
        m.string(6, doc);
        m.message(7, g);
        m.message(8, opset);
        m.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn varints_follow_the_wire_format() {
        let mut m = Message::default();
        m.varint(1);
        m.varint(300);
        m.uint(3, u64::MAX);
        assert_eq!(&m.0[..3], &[0x01, 0xAC, 0x02]);
        // Key (3 << 3 | 0) then ten bytes for a 64-bit value with the top bit set.
        assert_eq!(m.0[3], 0x18);
        assert_eq!(m.0.len(), 3 + 1 + 10);
    }
}
