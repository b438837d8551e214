# The Blender Cycles peer of `prism render` for the material extensions
# (issue 13): any glTF through Blender's importer, a uniform white world of
# strength 1, a look-at camera given in glTF coordinates, a linear OpenEXR
# for `prism diff` (and an sRGB PNG preview beside it).
#
#   blender -b --factory-startup -noaudio -P bench/blender/blender_materials.py -- \
#       MODEL.gltf OUT.exr [key=value ...]
#
# keys (glTF coordinates, as prism's --look-from/--look-at/--yfov):
#   res=320x180 spp=256 depth=16 from=0,0,3 at=0,0,0 yfov=0.6 threads=2
#   distribution=keep|GGX|MULTI_GGX  the Principled BSDFs' microfacet model
#                                    (keep: what the importer made)
#   volume=import|spec  import: the importer's Volume Absorption as it is
#                       (sigma_a = density (1 - colour), density =
#                       1/attenuationDistance); spec: rewritten to the glTF
#                       rule sigma_a = -ln(colour) / attenuationDistance
#                       (density = max sigma_a, colour = 1 - sigma_a/density)
#   sheen=import|off    off: drop the Velvet BSDF the importer adds for sheen
#   opaque=principled|spec  spec: every opaque, non-metallic Principled BSDF
#                       without clear coat or sheen becomes the glTF spec's
#                       fresnel_mix(Lambert, GGX) as Cycles nodes: Mix Shader
#                       of Diffuse BSDF (Lambert) and Glossy BSDF (GGX) by a
#                       Fresnel node of the IOR (Principled v1 uses Disney's
#                       diffuse, brighter at grazing angles for rough surfaces)
#   opaque=microfacet   as spec, but the GGX layer is a Principled BSDF with a
#                       black base (Specular F0/0.08: the dielectric Fresnel
#                       of each microfacet, F(v.h), as the spec's specular_brdf;
#                       the Glossy BSDF of opaque=spec has no Fresnel and takes
#                       the macro F(n.v) as its weight, 2-4x the spec's
#                       specular at 60-75 deg on a rough floor), added to the
#                       Lambert lobe weighted by w(n.v) from a Float Curve:
#   diffuse_weight=spec|vndf  (opaque=microfacet) spec: the spec's
#                       fresnel_mix weight averaged over the diffuse
#                       directions, w = 1 - E_l[Schlick(v.h)], h the half
#                       vector of v and l; vndf: 1 - E_h~VNDF(v)[Schlick(v.h)],
#                       the light the microfacets do not reflect (prism's
#                       deliberate deviation, docs/materials.md); both by quadrature here
#   coat=principled|spec  spec: a Principled BSDF with Clearcoat c > 0 becomes
#                       the spec's layering Mix(base, Glossy GGX(coat
#                       roughness), c x Fresnel(1.5)) = (1 - c F) base + c F
#                       coat, base the same Principled with Clearcoat 0
#                       (Principled v1 adds 0.25 c of its coat, base undimmed)
# Cycles is set to prism's estimator: box pixel filter of 1 px, no denoising,
# no adaptive sampling, no sample clamping, no light threshold, no glossy
# filter, reflective and refractive caustics on, `depth` bounces of every
# kind, Standard view transform (the EXR is scene-linear anyway).
import math
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import add_look_at_camera, fix_numpy, set_cycles_like_prism, set_white_world  # noqa: E402
from blender_spec_materials import microfacet_rewrite  # noqa: E402

fix_numpy("blender_materials.py")

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(argv) < 2:
    sys.exit("usage: blender -b -P blender_materials.py -- MODEL.gltf OUT.exr [key=value ...]")
model, out = argv[:2]
opt = {"res": "320x180", "spp": "256", "depth": "16", "from": "0,0,3", "at": "0,0,0", "yfov": "0.6",
       "threads": "2", "distribution": "keep", "volume": "import", "sheen": "import",
       "opaque": "principled", "coat": "principled", "diffuse_weight": "spec"}
for kv in argv[2:]:
    k, v = kv.split("=", 1)
    if k not in opt:
        sys.exit("blender_materials.py: unknown key " + k)
    opt[k] = v



bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
bpy.ops.import_scene.gltf(filepath=model)
for o in list(bpy.data.objects):
    if o.type in ("LIGHT", "CAMERA"):
        bpy.data.objects.remove(o)

report = []
for mat in bpy.data.materials:
    if not mat.use_nodes:
        continue
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    for node in list(nodes):
        if node.type == "BSDF_PRINCIPLED" and opt["distribution"] != "keep":
            node.distribution = opt["distribution"]
        if node.type == "VOLUME_ABSORPTION" and opt["volume"] == "spec":
            c, density = node.inputs["Color"].default_value, node.inputs["Density"].default_value
            sigma = [-math.log(max(c[i], 1e-6)) * density for i in range(3)]
            top = max(sigma)
            if top > 0:
                node.inputs["Density"].default_value = top
                node.inputs["Color"].default_value = (*(1 - s / top for s in sigma), 1.0)
            report.append("%s: volume sigma_a %s" % (mat.name, ", ".join("%.3f" % s for s in sigma)))
        if node.type == "BSDF_VELVET" and opt["sheen"] == "off":
            # the importer's Add Shader(Velvet, Principled): pass the Principled through
            for link in list(node.outputs[0].links):
                add = link.to_node
                other = [l.from_socket for l in add.inputs[1].links] if add.type == "ADD_SHADER" else []
                for out_link in list(add.outputs[0].links):
                    if other:
                        links.new(other[0], out_link.to_socket)
            report.append("%s: Velvet dropped" % mat.name)
        if node.type == "BSDF_PRINCIPLED" and opt["coat"] == "spec" and node.inputs["Clearcoat"].default_value > 0 \
                and not node.inputs["Clearcoat"].is_linked:
            c = node.inputs["Clearcoat"].default_value
            node.inputs["Clearcoat"].default_value = 0.0
            glossy = nodes.new("ShaderNodeBsdfGlossy")
            glossy.distribution = "GGX"
            glossy.inputs["Roughness"].default_value = node.inputs["Clearcoat Roughness"].default_value
            if node.inputs["Clearcoat Normal"].is_linked:
                links.new(node.inputs["Clearcoat Normal"].links[0].from_socket, glossy.inputs["Normal"])
            fresnel = nodes.new("ShaderNodeFresnel")
            fresnel.inputs["IOR"].default_value = 1.5
            scale = nodes.new("ShaderNodeMath")
            scale.operation = "MULTIPLY"
            scale.inputs[1].default_value = c
            links.new(fresnel.outputs[0], scale.inputs[0])
            mix = nodes.new("ShaderNodeMixShader")
            outs = list(node.outputs[0].links)
            links.new(scale.outputs[0], mix.inputs[0])
            links.new(node.outputs[0], mix.inputs[1])
            links.new(glossy.outputs[0], mix.inputs[2])
            for l in outs:
                links.new(mix.outputs[0], l.to_socket)
            report.append("%s: clear coat -> (1 - c F) base + c F GGX" % mat.name)
        if node.type == "BSDF_PRINCIPLED" and opt["opaque"] == "microfacet":
            line = microfacet_rewrite(mat, node, opt["diffuse_weight"])
            if line:
                report.append(line)
        if node.type == "BSDF_PRINCIPLED" and opt["opaque"] == "spec":
            i = node.inputs
            if (i["Transmission"].default_value == 0 and not i["Transmission"].is_linked and
                    i["Metallic"].default_value == 0 and not i["Metallic"].is_linked and
                    i["Clearcoat"].default_value == 0 and i["Sheen"].default_value == 0):
                diffuse = nodes.new("ShaderNodeBsdfDiffuse")
                glossy = nodes.new("ShaderNodeBsdfGlossy")
                glossy.distribution = "GGX"
                fresnel = nodes.new("ShaderNodeFresnel")
                mix = nodes.new("ShaderNodeMixShader")
                fresnel.inputs["IOR"].default_value = i["IOR"].default_value
                for dst in (diffuse.inputs["Color"],):
                    if i["Base Color"].is_linked:
                        links.new(i["Base Color"].links[0].from_socket, dst)
                    else:
                        dst.default_value = i["Base Color"].default_value
                diffuse.inputs["Roughness"].default_value = 0.0  # Lambert
                glossy.inputs["Roughness"].default_value = i["Roughness"].default_value
                links.new(fresnel.outputs[0], mix.inputs[0])
                links.new(diffuse.outputs[0], mix.inputs[1])
                links.new(glossy.outputs[0], mix.inputs[2])
                for l in list(node.outputs[0].links):
                    links.new(mix.outputs[0], l.to_socket)
                report.append("%s: Principled -> fresnel_mix(Lambert, GGX)" % mat.name)
    for node in nodes:
        if node.type == "BSDF_PRINCIPLED":
            report.append("%s: Principled %s" % (mat.name, node.distribution))

scene = bpy.context.scene
add_look_at_camera(scene, opt["from"], opt["at"], opt["yfov"])

set_white_world(scene)

cy = set_cycles_like_prism(scene, opt["res"], opt["spp"], opt["depth"], opt["threads"], out)
cy.caustics_reflective = True
cy.caustics_refractive = True
for line in sorted(set(report)):
    print("blender-materials:", line)
t0 = time.perf_counter()
bpy.ops.render.render(write_still=True)
print("blender-cycles: render %.2f s -> %s" % (time.perf_counter() - t0, out))
# an sRGB preview beside it (Standard view transform, clipped), for looking at
r = scene.render
r.image_settings.file_format = "PNG"
r.image_settings.color_depth = "8"
bpy.data.images["Render Result"].save_render(filepath=out.rsplit(".", 1)[0] + ".png", scene=scene)
