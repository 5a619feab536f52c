# SPDX-License-Identifier: GPL-3.0-or-later
"""bpy.ops.ridges.extract: in the UI modal with a timer (progress in the status bar, ESC
cancels); from scripts and in background mode it blocks. Errors are reported and leave the scene
as it was: the result is added only once the job has finished."""
import bpy
from bpy.props import FloatVectorProperty, StringProperty

from . import bindings, native_library, preferences, scene_result, sources
from .result import kept_umbilics, shown_ridges, unnormalised

POLL_SECONDS = 0.1

# Modal extractions in progress: (source name, progress, stage), for the panel.
running = {}


def _add_result(context, started, result):
    s = context.scene.ridges
    return scene_result.build(context.scene, started.source_name, result, s.filters(),
                              s.thickness, s.show_umbilics, started.source_object())


def _summary(result, filters):
    """What the user sees and what the filters hide (the CLI drops below-confidence ridges from
    its output; here they stay, hidden, for the live filters)."""
    ridges = int(shown_ridges(result, filters).sum())
    umbilics = int(kept_umbilics(result, filters).sum())
    return (f"Ridges: {ridges} ridges and {umbilics} umbilics shown, of {result.ridge_count} "
            f"and {len(result.umbilic_position)} ({len(result.points)} points)")


class RIDGES_OT_extract(bpy.types.Operator):
    """Extract the principal-curvature ridges of the active mesh or volume as curves"""
    bl_idname = "ridges.extract"
    bl_label = "Extract Ridges"
    bl_options = {"REGISTER", "UNDO"}

    # Sources other than the active object, for scripts and batch renders (not saved, not in
    # the Adjust Last Operation panel).
    filepath: StringProperty(
        name="File", subtype="FILE_PATH", options={"SKIP_SAVE", "HIDDEN"},
        description="Extract from this file (mesh, VDB, NRRD, NIfTI, points) instead of the "
                    "active object")
    polynomial: StringProperty(
        name="Polynomial", options={"SKIP_SAVE", "HIDDEN"},
        description="Extract from polynomial(x, y, z) = iso on `box` instead of the active object")
    box: FloatVectorProperty(name="Box", size=6, default=(-1, 1, -1, 1, -1, 1),
                             options={"SKIP_SAVE", "HIDDEN"},
                             description="xmin xmax ymin ymax zmin zmax")
    json_path: StringProperty(name="JSON", subtype="FILE_PATH", options={"SKIP_SAVE", "HIDDEN"},
                              description="Also write the result as JSON to this file")

    _started = None
    _timer = None

    def _start(self, context):
        try:
            settings = context.scene.ridges
            preferences.apply_defaults(settings)
            if self.filepath or self.polynomial:
                self._started = sources.start_external(settings, self.filepath, self.polynomial,
                                                       tuple(self.box))
            else:
                self._started = sources.start(context, context.active_object, settings)
            return True
        except (bindings.RidgesError, native_library.LibraryError, ValueError) as e:
            self.report({"ERROR"}, str(e))
            return False

    def _finish(self, context):
        """Adds the finished job's result; returns the operator's state."""
        started, self._started = self._started, None
        try:
            job = started.job
            state = job.wait()
            if state == bindings.CANCELLED:
                self.report({"WARNING"}, "Ridges: cancelled")
                return {"CANCELLED"}
            if state != bindings.DONE:
                self.report({"ERROR"}, f"Ridges: {job.error()}")
                return {"CANCELLED"}
            result = job.fetch()
            if started.size != 1.0:
                result = unnormalised(result, started.size, started.centre)
            if self.json_path and started.size != 1.0:
                # The library's JSON would be in the frame the object was sent in.
                self.report({"WARNING"}, "Ridges: no JSON written: the object was sent scaled "
                                         "to size 1 (its size is outside 0.01..1e5)")
            elif self.json_path:
                job.write_json(bpy.path.abspath(self.json_path))
            for notice in result.notices:
                self.report({"INFO"}, "Ridges: " + notice)
            if result.ridge_count == 0 and len(result.umbilic_position) == 0:
                why = f" ({result.notices[-1]})" if result.notices else ""
                self.report({"WARNING"}, f"Ridges: no ridges and no umbilics found{why}")
                if started.from_object or not len(result.surface_vertices):
                    # Nothing to show: a message and no empty objects; an earlier result of
                    # the source goes (it is not what these settings give).
                    scene_result.remove(started.source_name)
                else:
                    # A file or a polynomial has no object in the scene: its surface is what
                    # there is to see (a batch render of a sphere shows the sphere).
                    _add_result(context, started, result)
                return {"FINISHED"}
            _add_result(context, started, result)
            self.report({"INFO"}, _summary(result, context.scene.ridges.filters()))
            return {"FINISHED"}
        except Exception as e:  # never let an exception escape into Blender
            self.report({"ERROR"}, f"Ridges: {e}")
            return {"CANCELLED"}
        finally:
            started.job.free()
            started.cleanup()

    def execute(self, context):
        if not self._start(context):
            return {"CANCELLED"}
        return self._finish(context)

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        if not self._start(context):
            return {"CANCELLED"}
        wm = context.window_manager
        self._timer = wm.event_timer_add(POLL_SECONDS, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 100)
        running[self._started.source_name] = (0.0, "starting")
        return {"RUNNING_MODAL"}

    def modal(self, context, event):
        if event.type == "ESC":
            self._started.job.cancel()
        elif event.type != "TIMER":
            return {"PASS_THROUGH"}
        state, progress, stage = self._started.job.poll()
        if state == bindings.RUNNING:
            running[self._started.source_name] = (progress, stage)
            for area in context.screen.areas if context.screen else ():
                if area.type == "VIEW_3D":
                    area.tag_redraw()
            context.window_manager.progress_update(int(100 * progress))
            context.workspace.status_text_set(
                f"Ridges: {stage} {100 * progress:.0f} %  (Esc to cancel)")
            return {"RUNNING_MODAL"}
        self._end_modal(context)
        return self._finish(context)

    def cancel(self, context):
        # Blender ends the modal operator (window closed, file loaded): stop the job too.
        if self._started is not None:
            running.pop(self._started.source_name, None)
            self._started.job.cancel()
            self._started.job.free()
            self._started.cleanup()
            self._started = None
        self._end_modal(context)

    def _end_modal(self, context):
        if self._started is not None:
            running.pop(self._started.source_name, None)
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)


class RIDGES_OT_remove(bpy.types.Operator):
    """Remove the active object's ridges (its result collection)"""
    bl_idname = "ridges.remove"
    bl_label = "Remove Ridges"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        obj = context.active_object
        if obj is None or not scene_result.remove(obj.name):
            self.report({"WARNING"}, "Ridges: the active object has no ridges")
            return {"CANCELLED"}
        return {"FINISHED"}


classes = (RIDGES_OT_extract, RIDGES_OT_remove)


# Blender's own helper registers them in order and unregisters them in reverse.
register, unregister = bpy.utils.register_classes_factory(classes)
