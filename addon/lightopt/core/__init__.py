"""The Blender-independent part of the add-on: the ctypes bridge, array
packing, settings, units, arrow geometry and the worker job. Nothing in this
package imports bpy, so /usr/bin/python3 -m pytest tests it."""
