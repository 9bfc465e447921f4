"""Scene builders: recognition benchmarks in the seeds' protocol (objects seen among others).

The seeds test Berenson on 13 objects, 10 learning images and 100 test images each: the
teacher centres the object when learning; test views differ in angle, position and scale, among
other objects. This module builds such benchmarks from real images and writes them in the
project's CSV format (``image,label,x,y,object``), so that ``berenson learn/test/eval`` and the
reproduction can run on them. See ``docs/scenes.md`` for the choices.

Kinds
-----
``coil``
    COIL-100 objects (``objN__ANGLE.png``) pasted on cluttered table-top scenes (textures from
    scikit-image's bundled images plus other COIL objects as distractors).
``paintings``
    Paintings (a folder of images, by default the shared AIC set) hung on a museum wall between
    other framed paintings and wall labels, seen from several distances and yaw angles.
``builtin``
    As ``paintings``, with scikit-image's bundled images as the artworks: needs no shared data.
``folder``
    As ``paintings``, with any folder of images as the artworks.

Modules
-------
``params`` (what a set asks for and records), ``compose`` (masks, pasting, walls in
perspective, camera effects), ``sources`` (artworks and textures), ``builders`` (the COIL and
wall builders), ``build`` (``build_scenes``, ``preview``), ``multi`` (multi-object scenes),
``museum`` (views of the simulated museum).
"""

from berenson.experiments.scenes.build import assign_labels, build_scenes, preview
from berenson.experiments.scenes.compose import (
    camera_effects,
    compose_scene,
    frame_painting,
    hang_painting,
    mask_centroid,
    object_mask,
    paste_on_wall,
    view_wall,
    wall_homography,
)
from berenson.experiments.scenes.params import (
    BUILTIN_ARTWORKS,
    BUILTIN_TEXTURES,
    CSV_HEADER,
    FORMAT_VERSION,
    KINDS,
    LABELS,
    SceneObject,
    SceneParams,
    SceneSet,
)
from berenson.experiments.scenes.sources import builtin_image

__all__ = [
    "BUILTIN_ARTWORKS",
    "BUILTIN_TEXTURES",
    "CSV_HEADER",
    "FORMAT_VERSION",
    "KINDS",
    "LABELS",
    "SceneObject",
    "SceneParams",
    "SceneSet",
    "assign_labels",
    "build_scenes",
    "builtin_image",
    "camera_effects",
    "compose_scene",
    "frame_painting",
    "hang_painting",
    "mask_centroid",
    "object_mask",
    "paste_on_wall",
    "preview",
    "view_wall",
    "wall_homography",
]
