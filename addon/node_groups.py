# SPDX-License-Identifier: GPL-3.0-or-later
"""The Geometry Nodes groups that draw a stored result: the ridge objects are meshes of edges
whose points carry the result's attributes (k1, k2, confidence, ...), and these groups filter,
lift, tube and colour them. The filters are modifier inputs, so they are saved with the .blend
and work after reopening without the add-on holding anything in memory.

Built with Python on Blender 3.4 as on 4.x: only the group-interface calls differ (`inputs.new`
before 4.0, `interface.new_socket` after), and sockets are picked by name among the enabled ones
(3.4 nodes keep one hidden socket per data type)."""
import bpy

# Bumped when a group's nodes change: a .blend saved with an older group keeps it, new results
# get the new one.
VERSION = 1
RIDGES_GROUP = f"Ridges curves v{VERSION}"
UMBILICS_GROUP = f"Ridges umbilics v{VERSION}"

# Group inputs (name, socket type, default); their order is the modifier's.
RIDGE_INPUTS = (
    ("Radius", "NodeSocketFloat", 0.01),
    ("Min Confidence", "NodeSocketFloat", 0.0),
    ("Min Length", "NodeSocketFloat", 0.0),      # fraction of the model size
    ("Min Strength", "NodeSocketFloat", 0.0),
    ("Min Sharpness", "NodeSocketFloat", 0.0),
    ("Material", "NodeSocketMaterial", None),
)
UMBILIC_INPUTS = (
    ("Radius", "NodeSocketFloat", 0.01),
    ("Min Confidence", "NodeSocketFloat", 0.0),
    ("Material", "NodeSocketMaterial", None),
)


def _socket(sockets, name):
    for s in sockets:
        if s.name == name and s.enabled:
            return s
    raise KeyError(name)


def _new_input(tree, name, kind):
    if hasattr(tree, "interface"):  # 4.0+
        return tree.interface.new_socket(name, in_out="INPUT", socket_type=kind)
    return tree.inputs.new(kind, name)


def _new_output(tree, name, kind):
    if hasattr(tree, "interface"):
        return tree.interface.new_socket(name, in_out="OUTPUT", socket_type=kind)
    return tree.outputs.new(kind, name)


class _Builder:
    def __init__(self, name, inputs):
        self.tree = bpy.data.node_groups.new(name, "GeometryNodeTree")
        _new_input(self.tree, "Geometry", "NodeSocketGeometry")
        for n, kind, default in inputs:
            socket = _new_input(self.tree, n, kind)
            if default is not None:
                socket.default_value = default
        _new_output(self.tree, "Geometry", "NodeSocketGeometry")
        self.group_in = self.tree.nodes.new("NodeGroupInput")
        self.group_out = self.tree.nodes.new("NodeGroupOutput")

    def node(self, kind, **props):
        n = self.tree.nodes.new(kind)
        for k, v in props.items():
            setattr(n, k, v)
        return n

    def link(self, out, node, name):
        self.tree.links.new(out, _socket(node.inputs, name) if isinstance(name, str)
                            else node.inputs[name])

    def input(self, name):
        return _socket(self.group_in.outputs, name)

    def attribute(self, name, data_type="FLOAT"):
        n = self.node("GeometryNodeInputNamedAttribute", data_type=data_type)
        _socket(n.inputs, "Name").default_value = name
        return _socket(n.outputs, "Attribute")

    def below(self, value, threshold):
        """value < threshold, as a boolean field."""
        n = self.node("FunctionNodeCompare", data_type="FLOAT", operation="LESS_THAN")
        self.tree.links.new(value, _socket(n.inputs, "A"))
        self.tree.links.new(threshold, _socket(n.inputs, "B"))
        return n.outputs[0]

    def either(self, a, b):
        n = self.node("FunctionNodeBooleanMath", operation="OR")
        self.tree.links.new(a, n.inputs[0])
        self.tree.links.new(b, n.inputs[1])
        return n.outputs[0]

    def delete_points(self, geometry, selection):
        n = self.node("GeometryNodeDeleteGeometry", domain="POINT")
        self.tree.links.new(geometry, _socket(n.inputs, "Geometry"))
        self.tree.links.new(selection, _socket(n.inputs, "Selection"))
        return _socket(n.outputs, "Geometry")

    def set_material(self, geometry):
        n = self.node("GeometryNodeSetMaterial")
        self.tree.links.new(geometry, _socket(n.inputs, "Geometry"))
        self.tree.links.new(self.input("Material"), _socket(n.inputs, "Material"))
        return _socket(n.outputs, "Geometry")

    def smooth(self, geometry):
        n = self.node("GeometryNodeSetShadeSmooth")
        self.tree.links.new(geometry, _socket(n.inputs, "Geometry"))
        return _socket(n.outputs, "Geometry")

    def finish(self, geometry):
        self.tree.links.new(geometry, _socket(self.group_out.inputs, "Geometry"))
        return self.tree


def _ridges_group():
    """Points of hidden ridges deleted, edges to curves, each point lifted along `lift_direction`
    by `lift` + Radius (so the tube sits on the shown surface instead of inside it), tubes."""
    b = _Builder(RIDGES_GROUP, RIDGE_INPUTS)
    hidden = b.below(b.attribute("ridge_confidence"), b.input("Min Confidence"))
    for attr, limit in (("length", "Min Length"), ("strength", "Min Strength"),
                        ("sharpness", "Min Sharpness")):
        hidden = b.either(hidden, b.below(b.attribute(attr), b.input(limit)))
    kept = b.delete_points(_socket(b.group_in.outputs, "Geometry"), hidden)
    curve = b.node("GeometryNodeMeshToCurve")
    b.link(kept, curve, "Mesh")
    height = b.node("ShaderNodeMath", operation="ADD")
    b.link(b.attribute("lift"), height, 0)
    b.link(b.input("Radius"), height, 1)
    offset = b.node("ShaderNodeVectorMath", operation="SCALE")
    b.link(b.attribute("lift_direction", "FLOAT_VECTOR"), offset, "Vector")
    b.link(height.outputs[0], offset, "Scale")
    lifted = b.node("GeometryNodeSetPosition")
    b.link(_socket(curve.outputs, "Curve"), lifted, "Geometry")
    b.link(_socket(offset.outputs, "Vector"), lifted, "Offset")
    profile = b.node("GeometryNodeCurvePrimitiveCircle", mode="RADIUS")
    _socket(profile.inputs, "Resolution").default_value = 8
    b.link(b.input("Radius"), profile, "Radius")
    tube = b.node("GeometryNodeCurveToMesh")
    b.link(_socket(lifted.outputs, "Geometry"), tube, "Curve")
    b.link(_socket(profile.outputs, "Curve"), tube, "Profile Curve")
    _socket(tube.inputs, "Fill Caps").default_value = True
    return b.finish(b.set_material(b.smooth(_socket(tube.outputs, "Mesh"))))


def _umbilics_group():
    """Umbilics below the confidence deleted, a small sphere on each of the others."""
    b = _Builder(UMBILICS_GROUP, UMBILIC_INPUTS)
    hidden = b.below(b.attribute("confidence"), b.input("Min Confidence"))
    kept = b.delete_points(_socket(b.group_in.outputs, "Geometry"), hidden)
    sphere = b.node("GeometryNodeMeshIcoSphere")
    b.link(b.input("Radius"), sphere, "Radius")
    _socket(sphere.inputs, "Subdivisions").default_value = 2
    marker = b.set_material(b.smooth(_socket(sphere.outputs, "Mesh")))
    instances = b.node("GeometryNodeInstanceOnPoints")
    b.link(kept, instances, "Points")
    b.link(marker, instances, "Instance")
    real = b.node("GeometryNodeRealizeInstances")
    b.link(_socket(instances.outputs, "Instances"), real, "Geometry")
    return b.finish(_socket(real.outputs, "Geometry"))


def group(kind, created):
    """The shared group for "ridges" or "umbilics", built on first use (appended to `created`
    then, so a failed build can remove it)."""
    name, build = ((RIDGES_GROUP, _ridges_group) if kind == "ridges"
                   else (UMBILICS_GROUP, _umbilics_group))
    tree = bpy.data.node_groups.get(name)
    if tree is None:
        tree = build()
        created.append(tree)
    return tree


def _identifiers(tree):
    items = (tree.interface.items_tree if hasattr(tree, "interface") else tree.inputs)
    return {s.name: s.identifier for s in items
            if getattr(s, "in_out", "INPUT") == "INPUT" and s.name != "Geometry"}


def attach(obj, tree):
    mod = obj.modifiers.new("Ridges", "NODES")
    mod.node_group = tree
    return mod


def set_inputs(obj, **values):
    """Sets the Ridges modifier's inputs by name (Min_Confidence= for "Min Confidence")."""
    mod = obj.modifiers.get("Ridges")
    if mod is None or mod.node_group is None:
        return
    ids = _identifiers(mod.node_group)
    for key, value in values.items():
        name = key.replace("_", " ")
        if name in ids:
            mod[ids[name]] = value
    obj.update_tag()


def get_input(obj, name):
    mod = obj.modifiers.get("Ridges")
    return mod[_identifiers(mod.node_group)[name]]
