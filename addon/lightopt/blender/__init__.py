"""The bpy side of the add-on: properties, panel, operators, lamps, overlay."""
import bpy

from . import export_job, operators, panel, preferences, properties, session


def register():
    preferences.register()
    properties.register()
    for cls in operators.CLASSES + export_job.CLASSES + panel.CLASSES:
        bpy.utils.register_class(cls)
    # Load the library now: the solver settings are made from its option
    # registry. When it is missing the add-on still registers and the panel
    # says how to fix it.
    try:
        properties.register_solver(session.registry())
    except (session.UserError, ValueError) as error:
        session.settings_error = str(error)
        print(f"lightopt: {error}")


def unregister():
    session.clear()
    for cls in reversed(operators.CLASSES + export_job.CLASSES + panel.CLASSES):
        bpy.utils.unregister_class(cls)
    properties.unregister()
    preferences.unregister()
