"""Vision front end: saliency, focus points, log-polar local views."""

from berenson.vision.frontend import FrontEnd, FrontEndParams, Views, extract_views

__all__ = ["FrontEnd", "FrontEndParams", "Views", "extract_views"]
