"""Pictures of runs: gait diagrams and traces (:mod:`.plots`), offscreen videos (:mod:`.video`),
the gait comparison figure (:mod:`.compare`).

Modules import matplotlib / MuJoCo's renderer only when used, so the rest of the
package does not need a display or an OpenGL library.
"""
