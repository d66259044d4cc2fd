"""What every surfvol operator shares: durations, progress, and when an operator on the active mesh can run."""
from . import native


def format_duration(seconds):
    return f"{seconds * 1e3:.1f} ms" if seconds < 1 else f"{seconds:.2f} s"


class ProgressForwarder:
    """The module's progress callback, forwarded to the window manager's
    progress indicator (wm.progress_begin/update/end)."""

    def __init__(self, window_manager):
        self.window_manager = window_manager

    def __enter__(self):
        self.window_manager.progress_begin(0.0, 1.0)
        return self

    def __call__(self, fraction):
        self.window_manager.progress_update(fraction)
        return True  # never cancels: execute() runs to the end

    def scaled(self, begin, end):
        """A callback that reports its fraction f as begin + (end - begin) f: one stage of the work."""
        return lambda fraction: self(begin + (end - begin) * fraction)

    def __exit__(self, *exc_info):
        self.window_manager.progress_end()


def unavailable_message(context, *, active_mesh=True, changes_mesh=True):
    """Why the operator cannot run on `context`, or None if it can.

    `active_mesh`: it works on the active object, which must be a mesh;
    `changes_mesh`: it changes that mesh, which must not be linked from a library.
    """
    if native.module is None:
        return native.problem
    obj = context.active_object
    if active_mesh and (obj is None or obj.type != 'MESH'):
        return "The active object must be a mesh"
    if context.mode != 'OBJECT':
        return "Switch to Object Mode first"
    if active_mesh and changes_mesh and obj.data.library is not None:
        return f"The mesh {obj.data.name!r} is linked from a library and cannot be changed"
    return None


def poll_with_message(operator_class, message):
    """An operator's poll(): True if `message` (why it cannot run) is None, else shows it and False."""
    if message:
        operator_class.poll_message_set(message)
    return message is None


class ActiveMeshOperator:
    """Mixin for operators on the active mesh in Object Mode: greys them out,
    with the reason as the tooltip, when unavailable_message() objects."""

    @classmethod
    def poll(cls, context):
        return poll_with_message(cls, unavailable_message(context))
