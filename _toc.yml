# Table of contents of the SCARA robot-control book (Jupyter Book 1.x).
#
# Front matter ("Getting started"): book/how_to_use (prerequisites, time per
# chapter and the map of the chapters, computed from the chapters' sources by
# scara/course.py), then book/how_to_run.
# Order of the course (one notebook per section, in report order); add each
# notebook to its part as it is written:
#   notebooks/00_model                     the symbolic model (Appendix A)
#   notebooks/01_manipulability            manipulability ellipsoids
#   notebooks/02_trajectory                trajectory planning (and Appendix B)
#   notebooks/03_inverse_kinematics        closed-loop inverse kinematics
#   notebooks/04_redundancy                redundancy resolution
#   notebooks/05_motion_control            PD with gravity compensation, inverse dynamics
#   notebooks/06_robust_control            robust (sliding-mode) control
#   notebooks/07_adaptive_control          adaptive control
#   notebooks/08_impedance_force_control   impedance and force control
#   notebooks/09_potentials                artificial potentials
#   notebooks/10_controller_in_c           the model and the laws as C: generated, verified, timed
#                                          (part "Implementation": the report's next step)
# then the conclusion, the back matter (book/errata, book/references) and the API
# reference: book/api (its index) and one page per subpackage in book/api/.
#
# The chapters are numbered across parts (html.use_multitoc_numbering in
# _config.yml): the parts with `numbered: true` count on from one another; the
# intro (the root), "Getting started", "Reference" and "API reference" are not
# numbered.
format: jb-book
root: book/intro
parts:
  - caption: Getting started
    chapters:
      - file: book/how_to_use
      - file: book/how_to_run
  - caption: Model
    numbered: true
    chapters:
      - file: notebooks/00_model
  - caption: Kinematics
    numbered: true
    chapters:
      - file: notebooks/01_manipulability
      - file: notebooks/02_trajectory
      - file: notebooks/03_inverse_kinematics
      - file: notebooks/04_redundancy
  - caption: Dynamics
    numbered: true
    chapters:
      - file: notebooks/05_motion_control
      - file: notebooks/06_robust_control
      - file: notebooks/07_adaptive_control
  - caption: Interaction and planning
    numbered: true
    chapters:
      - file: notebooks/08_impedance_force_control
      - file: notebooks/09_potentials
  - caption: Implementation
    numbered: true
    chapters:
      - file: notebooks/10_controller_in_c
  - caption: Conclusion
    numbered: true
    chapters:
      - file: book/conclusion
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/references
  - caption: API reference
    chapters:
      - file: book/api
        sections:
          - file: book/api/core
          - file: book/api/symbolic
          - file: book/api/sim
          - file: book/api/study
          - file: book/api/control
          - file: book/api/planning
          - file: book/api/experiments
          - file: book/api/viz
