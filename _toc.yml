# Table of contents of the SCARA robot-control book (Jupyter Book 1.x).
#
# Order of the course (one notebook per section, in report order); add each
# notebook to the "Model"/later parts as it is written:
#   notebooks/00_model                     the symbolic model (Appendix A)
#   notebooks/01_manipulability            manipulability ellipsoids
#   notebooks/02_trajectory                trajectory planning (and Appendix B)
#   notebooks/03_inverse_kinematics        closed-loop inverse kinematics
#   notebooks/04_redundancy                redundancy resolution
#   notebooks/05_robust_control            robust (sliding-mode) control
#   notebooks/06_adaptive_control          adaptive control
#   notebooks/07_impedance_force_control   impedance and force control
#   notebooks/08_potentials                artificial potentials
# then the back matter: book/references, book/api.
format: jb-book
root: book/intro
parts:
  - caption: Model
    chapters:
      - file: notebooks/00_model
  - caption: Kinematics
    chapters:
      - file: notebooks/01_manipulability
      - file: notebooks/02_trajectory
      - file: notebooks/03_inverse_kinematics
      - file: notebooks/04_redundancy
  - caption: Dynamics
    chapters:
      - file: notebooks/05_robust_control
  - caption: Reference
    chapters:
      - file: book/errata
      - file: book/references
      - file: book/api
