# The render engine: F12 / animation frame -> export, `prism render`,
# result. prism runs as a separate process: a crash or a bad scene cannot
# take Blender down, and Esc sends it SIGINT, on which it finishes its
# current pass and writes what it has (that image becomes the result).
import os
import pty
import re
import select
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import bpy

from . import properties, scene_export

PROGRESS = re.compile(rb"rendering \[[= ]*\]\s*(\d+)%")


class PrismFailure(Exception):
    """prism's one-line errors (or the add-on's own), shown as Blender reports."""


def find_executable(context):
    prefs = properties.preferences(context)
    path = bpy.path.abspath(prefs.executable) if prefs and prefs.executable else ""
    if path:
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise PrismFailure(f"prism executable not found: {path} (set it in Preferences > Add-ons > prism)")
        return path
    found = shutil.which("prism")
    if found:
        return found
    repo = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "bin", "prism")
    if os.path.isfile(repo) and os.access(repo, os.X_OK):
        return os.path.normpath(repo)
    raise PrismFailure("prism executable not found: not on PATH and no build/bin/prism beside the add-on "
                       "(set it in Preferences > Add-ons > prism)")


def prism_module(executable):
    """The Python module of the executable's build (build/python), to read
    the EXR's layers; None when Blender's Python cannot import it."""
    folder = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(executable))), "python")
    if folder not in sys.path and os.path.isdir(folder):
        sys.path.insert(0, folder)
    try:
        import prism

        return prism
    except ImportError:
        return None


class PrismRenderEngine(bpy.types.RenderEngine):
    bl_idname = "PRISM"
    bl_label = "prism"
    bl_use_preview = False
    bl_use_postprocess = True

    def update_render_passes(self, scene=None, renderlayer=None):
        self.register_pass(scene, renderlayer, "Combined", 4, "RGBA", "COLOR")
        s = scene.prism
        for name, bname, n, ids, kind, _ in properties.AOVS:
            if getattr(s, "aov_" + name):
                self.register_pass(scene, renderlayer, bname, n, ids, kind)

    def render(self, depsgraph):
        scene = depsgraph.scene
        try:
            self.render_frame(depsgraph, scene)
        except PrismFailure as e:
            for line in str(e).splitlines():
                self.report({"ERROR"}, line)
        except RuntimeError as e:
            self.report({"ERROR"}, "prism: " + str(e))

    # -- one frame ----------------------------------------------------------
    def render_frame(self, depsgraph, scene):
        s = scene.prism
        exe = find_executable(bpy.context)
        scale = scene.render.resolution_percentage / 100.0
        width, height = int(scene.render.resolution_x * scale), int(scene.render.resolution_y * scale)
        folder = tempfile.mkdtemp(prefix="prism-blender-")
        prefs = properties.preferences()
        try:
            self.update_stats("", "prism: exporting the scene (glTF)")
            t0 = time.perf_counter()
            gltf = os.path.join(folder, "scene.gltf")
            scene_export.export_gltf(gltf, s.lighting_mode, s.keep_original_textures)
            t_export = time.perf_counter() - t0
            warnings = []
            exr = os.path.join(folder, "render.exr")
            aovs = [a for a in properties.AOVS if getattr(s, "aov_" + a[0])]
            module = prism_module(exe) if aovs else None
            if aovs and module is None:
                warnings.append("AOV passes need the prism Python module (build/python) in Blender's Python; "
                                "rendering without them")
                aovs = []
            cmd = [exe, "render", gltf, "-o", exr, "--no-png", "--res", f"{width}x{height}", "--spp", str(s.spp),
                   "--max-depth", str(s.max_depth), "--threads", str(s.threads),
                   "--seed", str(s.seed + (scene.frame_current if s.seed_per_frame else 0)),
                   "--lighting-mode", s.lighting_mode, "--integrator", s.integrator]
            if s.noise_threshold > 0:
                cmd += ["--noise-threshold", repr(s.noise_threshold), "--min-spp", str(s.min_spp)]
            if s.keep_original_textures:
                # The export then refers to the .blend's own image files
                # where they are, outside the temporary folder.
                cmd.append("--allow-outside-uris")
            if s.illuminant == "CSV":
                if not s.illuminant_csv:
                    raise PrismFailure("prism: illuminant CSV: no file chosen")
                cmd += ["--illuminant", bpy.path.abspath(s.illuminant_csv)]
            else:
                cmd += ["--illuminant", s.illuminant]
            if s.uplift == "cube":
                if not s.cube:
                    raise PrismFailure("prism: cube: no cube file chosen")
                cmd += ["--cube", bpy.path.abspath(s.cube)]
            else:
                cmd += ["--uplift", s.uplift]
            cmd += scene_export.camera_args(scene, depsgraph, width, height)
            cmd += scene_export.world_args(scene, folder, warnings)
            if aovs:
                cmd += ["--aov", ",".join(a[0] for a in aovs)]
            if s.spectral:
                cmd += ["--spectral", s.spectral_range]
            for w in warnings:
                self.report({"WARNING"}, "prism: " + w)
            print("prism: command:", shlex.join(cmd), flush=True)
            cancelled, lines = self.run(cmd)
            if not os.path.exists(exr):
                raise PrismFailure("\n".join(l for l in lines if l.startswith("prism:") and "warning" not in l)
                                   or f"prism: {exe} failed without a message")
            for l in lines:
                if l.startswith("prism: warning:"):
                    self.report({"WARNING"}, l)
            self.load_result(exr, width, height, aovs, module, scene)
            if s.spectral:
                dest = scene_export.copy_spectral(exr, s.spectral_dir, scene)
                print("prism: spectral EXR:", dest, flush=True)
            summary = next((l for l in lines if l.startswith("prism: rendered")), "")
            if cancelled:
                self.report({"WARNING"}, next((l for l in lines if "interrupted" in l), "prism: cancelled"))
            self.update_stats("", f"prism: export {t_export:.2f} s; " + summary[len("prism: "):])
            print(f"prism: export {t_export:.2f} s;", summary, flush=True)
        finally:
            if prefs and prefs.keep_export:
                print("prism: kept", folder, flush=True)
            else:
                shutil.rmtree(folder, ignore_errors=True)

    def run(self, cmd):
        """Runs prism with stderr on a pseudo-terminal (so it draws its
        progress bar, which becomes Blender's progress); Esc -> SIGINT.
        Returns (cancelled, the lines prism printed)."""
        master, slave = pty.openpty()
        try:
            proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=slave)
        except OSError as e:
            os.close(master), os.close(slave)
            raise PrismFailure(f"prism: cannot run {cmd[0]}: {e.strerror}")
        os.close(slave)
        data, cancelled = b"", False
        try:
            while True:
                ready, _, _ = select.select([master], [], [], 0.1)
                if ready:
                    try:
                        chunk = os.read(master, 65536)
                    except OSError:  # the child closed the terminal
                        chunk = b""
                    if not chunk and proc.poll() is not None:
                        break
                    data += chunk
                    m = None
                    for m in PROGRESS.finditer(data[-4096:]):
                        pass
                    if m:
                        self.update_progress(int(m.group(1)) / 100.0)
                elif proc.poll() is not None:
                    break
                if not cancelled and self.test_break():
                    cancelled = True
                    proc.send_signal(signal.SIGINT)  # prism writes what it has and exits
            proc.wait()
        finally:
            os.close(master)
        text = data.decode("utf-8", "replace").replace("\r\n", "\n")
        lines = [l.strip() for l in re.split(r"[\r\n]", text) if l.strip().startswith("prism:")]
        return cancelled, lines

    def load_result(self, exr, width, height, aovs, module, scene):
        view_layer = bpy.context.view_layer
        for _, bname, n, ids, _, flag in aovs:
            if not (flag and getattr(view_layer, flag, False)):  # else Blender adds the pass itself
                self.add_pass(bname, n, ids)
        result = self.begin_result(0, 0, width, height)
        layer = result.layers[0]
        if module is None:
            layer.load_from_file(exr)
        else:
            import numpy as np

            ch = module.read_exr(exr)["channels"]

            def rows(*names, fill=None):
                a = np.stack([ch[n] for n in names] + ([np.full_like(ch[names[0]], fill)] if fill is not None else []), -1)
                return a[::-1].reshape(-1, a.shape[-1])  # Blender's rows go bottom up

            layer.passes["Combined"].rect = rows("R", "G", "B", fill=1.0)
            layout = {"albedo": ("albedo.R", "albedo.G", "albedo.B"), "normal": ("N.X", "N.Y", "N.Z"), "depth": ("Z",),
                      "position": ("P.X", "P.Y", "P.Z"), "uv": ("UV.U", "UV.V"), "material": ("IndexMA.X",),
                      "instance": ("IndexOB.X",)}
            for name, bname, n, *_ in aovs:
                p = layer.passes.get(bname)
                if p is not None:
                    p.rect = rows(*layout[name], fill=1.0) if name == "uv" else rows(*layout[name])
        self.end_result(result)
