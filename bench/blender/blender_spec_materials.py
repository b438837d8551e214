# The glTF spec's opaque dielectric as Cycles nodes (the materials peer's
# `opaque=microfacet`, moved here from blender_materials.py so that every
# Cycles peer can use it): a Principled BSDF becomes Lambert x w(n.v) + a GGX
# layer with the microfacet Fresnel F(v.h), w from diffuse_weight() below
# (form "spec": the spec's fresnel_mix weight; "vndf": prism's 1 - F over
# visible normals). Principled v1's Burley diffuse is brighter at grazing
# angles (docs/measurements/peers.md, "Disney diffuse").
import math


def diffuse_weight(mu, f0, alpha, form):
    """The Lambert lobe's weight at cos(theta_v) = mu under a GGX layer of
    Schlick F0 f0 (see diffuse_weight= above), by midpoint quadrature."""
    import numpy as np

    mu = max(mu, 1e-3)
    v = np.array([math.sqrt(1 - mu * mu), 0.0, mu])
    nt, npph = 96, 192
    th = (np.arange(nt) + 0.5) / nt * (math.pi / 2)
    ph = (np.arange(npph) + 0.5) / npph * (2 * math.pi)
    T, P = np.meshgrid(th, ph, indexing="ij")
    d = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1)
    dw = np.sin(T) * (math.pi / 2 / nt) * (2 * math.pi / npph)
    schlick = lambda c: f0 + (1 - f0) * (1 - np.clip(c, 0, 1)) ** 5
    if form == "spec":  # d = l, cosine-weighted
        h = d + v
        h /= np.linalg.norm(h, axis=-1, keepdims=True)
        w = d[..., 2] / math.pi * dw
        return 1 - float((schlick(h @ v) * w).sum() / w.sum())
    a2 = alpha * alpha  # d = h, visible normals: G1(v) max(0, v.h) D(h) / v.z
    D = a2 / (math.pi * (d[..., 2] ** 2 * (a2 - 1) + 1) ** 2)
    w = np.maximum(d @ v, 0) * D * dw
    return 1 - float((schlick(d @ v) * w).sum() / w.sum())


def microfacet_rewrite(mat, node, form):
    """Rewrites one Principled BSDF of `mat` (opaque, non-metallic, no coat or
    sheen, constant roughness) to the spec's form; a report line, or None."""
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    i = node.inputs
    if (i["Transmission"].default_value == 0 and not i["Transmission"].is_linked and
            i["Metallic"].default_value == 0 and not i["Metallic"].is_linked and
            i["Clearcoat"].default_value == 0 and i["Sheen"].default_value == 0 and
            not i["Roughness"].is_linked):
        ior, rough = i["IOR"].default_value, i["Roughness"].default_value
        f0 = ((ior - 1) / (ior + 1)) ** 2
        spec = nodes.new("ShaderNodeBsdfPrincipled")
        spec.distribution = "GGX"
        for k, val in (("Base Color", (0, 0, 0, 1)), ("Metallic", 0.0), ("Specular", f0 / 0.08),
                       ("Specular Tint", 0.0), ("Roughness", rough), ("Sheen", 0.0), ("Clearcoat", 0.0),
                       ("Transmission", 0.0)):
            spec.inputs[k].default_value = val
        if i["Normal"].is_linked:
            links.new(i["Normal"].links[0].from_socket, spec.inputs["Normal"])
        # w(n.v): |Normal . Incoming| through a Float Curve of 33 points
        geo = nodes.new("ShaderNodeNewGeometry")
        dot = nodes.new("ShaderNodeVectorMath")
        dot.operation = "DOT_PRODUCT"
        links.new(geo.outputs["Normal"], dot.inputs[0])
        links.new(geo.outputs["Incoming"], dot.inputs[1])
        absn = nodes.new("ShaderNodeMath")
        absn.operation = "ABSOLUTE"
        links.new(dot.outputs["Value"], absn.inputs[0])
        curve = nodes.new("ShaderNodeFloatCurve")
        links.new(absn.outputs[0], curve.inputs["Value"])
        pts = curve.mapping.curves[0].points
        xs = [k / 32 for k in range(33)]
        ys = [diffuse_weight(x, f0, rough * rough, form) for x in xs]
        pts[0].location, pts[1].location = (xs[0], ys[0]), (xs[-1], ys[-1])
        for x, y in zip(xs[1:-1], ys[1:-1]):
            pts.new(x, y)
        curve.mapping.clip_min_y, curve.mapping.clip_max_y = 0.0, 1.0
        curve.mapping.update()
        tint = nodes.new("ShaderNodeVectorMath")
        tint.operation = "SCALE"
        if i["Base Color"].is_linked:
            links.new(i["Base Color"].links[0].from_socket, tint.inputs[0])
        else:
            tint.inputs[0].default_value = i["Base Color"].default_value[:3]
        links.new(curve.outputs["Value"], tint.inputs["Scale"])
        diffuse = nodes.new("ShaderNodeBsdfDiffuse")
        diffuse.inputs["Roughness"].default_value = 0.0  # Lambert
        links.new(tint.outputs["Vector"], diffuse.inputs["Color"])
        if i["Normal"].is_linked:
            links.new(i["Normal"].links[0].from_socket, diffuse.inputs["Normal"])
        add = nodes.new("ShaderNodeAddShader")
        links.new(diffuse.outputs[0], add.inputs[0])
        links.new(spec.outputs[0], add.inputs[1])
        for l in list(node.outputs[0].links):
            links.new(add.outputs[0], l.to_socket)
        return ("%s: Principled -> Lambert x w(n.v) [%s: %.3f at n.v 1, %.3f at 0.5, %.3f at 0.25] + "
                "GGX with F(v.h)" % (mat.name, form, ys[-1], ys[16], ys[8]))
    return None
