"""Just enough of the protobuf wire format to list an ONNX file's operators, opset and graph
outputs without the onnx package (field numbers from onnx.proto: ModelProto.graph 7,
opset_import 8; GraphProto.node 1, output 12; NodeProto.op_type 4; ValueInfoProto.name 1,
type 2; TypeProto.tensor_type 1; Tensor.shape 2; TensorShapeProto.dim 1; Dimension.dim_value 1;
OperatorSetIdProto.version 2)."""


def _varint(buf, pos):
    value = shift = 0
    while True:
        b = buf[pos]
        pos += 1
        value |= (b & 0x7F) << shift
        shift += 7
        if not b & 0x80:
            return value, pos


def fields(buf):
    """[(field number, wire type, value)] of one message; length-delimited values as bytes."""
    out, pos = [], 0
    while pos < len(buf):
        key, pos = _varint(buf, pos)
        num, wire = key >> 3, key & 7
        if wire == 0:
            val, pos = _varint(buf, pos)
        elif wire == 1:
            val, pos = buf[pos:pos + 8], pos + 8
        elif wire == 2:
            n, pos = _varint(buf, pos)
            val, pos = buf[pos:pos + n], pos + n
        elif wire == 5:
            val, pos = buf[pos:pos + 4], pos + 4
        else:
            raise ValueError(f"unsupported wire type {wire}")
        out.append((num, wire, val))
    return out


def _get(msg, num):
    return [v for n, _, v in fields(msg) if n == num]


def summary(path):
    """{'ops': [op_type per node], 'opsets': [versions], 'outputs': [(name, [dims])]}."""
    model = open(path, "rb").read()
    graph = _get(model, 7)[0]
    ops = [_get(node, 4)[0].decode() for node in _get(graph, 1)]
    opsets = [(_get(o, 2) or [0])[0] for o in _get(model, 8)]
    outputs = []
    for vi in _get(graph, 12):
        name = _get(vi, 1)[0].decode()
        shape = _get(_get(_get(vi, 2)[0], 1)[0], 2)[0]
        outputs.append((name, [(_get(d, 1) or [None])[0] for d in _get(shape, 1)]))
    return {"ops": ops, "opsets": opsets, "outputs": outputs}
