"""Social referencing from faces (Paladyn seed section 4, Fig. 3; MODEL.md section 7).

- :mod:`~berenson.social.expressions`: the internal state IS and the expression names
- :mod:`~berenson.social.faces`: face images by person and expression (a folder, or built-in
  drawn faces that need no data)
- :mod:`~berenson.social.partner`: a simulated partner who imitates the robot
- :mod:`~berenson.social.game`: the imitation game (Cond.1), step by step
- :mod:`~berenson.social.isp`: the ISP group (SAW + LMS towards IS), recognition in use mode,
  the fer file
- :mod:`~berenson.social.teacher`: the recognised face as the teaching signal (Cond.2)
- :mod:`~berenson.social.evaluate`: accuracy, confusion matrix, leave-subjects-out, the HOG
  anchor
"""
