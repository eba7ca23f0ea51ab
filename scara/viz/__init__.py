"""Presentation helpers for the notebooks of the book (the top layer: matplotlib, ipywidgets).

Modules:

* :mod:`scara.viz.tables`: Markdown tables of the model (parameters, errata of the report's
  Appendix A, identifiable parameters) and LaTeX in the book's notation;
* :mod:`scara.viz.equations`: long symbolic expressions broken into display equations that fit the column;
* :mod:`scara.viz.errata`: errata of a printed matrix as a narrow table, long expressions folded away;
* :mod:`scara.viz.schematic`: the labelled drawing of the robot (frames, joints, link lengths);
* :mod:`scara.viz.robot`: the SCARA drawn in 3-D and from above, updatable for animations;
* :mod:`scara.viz.style`: colours, sizes, fonts and slider settings, shared by every module;
* :mod:`scara.viz.timeseries`: the time plots of every chapter (errors, joints, torques, path, poles);
* :mod:`scara.viz.ellipses`: ellipses and ellipsoids as drawn (geometry, scales, legends);
* :mod:`scara.viz.manipulability`: manipulability ellipsoids on the robot, their animations (section 2);
* :mod:`scara.viz.pose_ellipsoids`: one pose's ellipsoids: figure, live widget, static slider (section 2);
* :mod:`scara.viz.trajectory`: the planned path, its tables and the trip's animation (section 3);
* :mod:`scara.viz.replanning`: the trip replanned under sliders (timing fractions, via advances) (section 3);
* :mod:`scara.viz.timing`: speed profiles and kinematics of the timing laws (section 3);
* :mod:`scara.viz.curves`: the circle substitution of the report's Appendix B;
* :mod:`scara.viz.clik`: the CLIK algorithms' runs, error dynamics and stability sliders (section 4);
* :mod:`scara.viz.redundancy`: null-space objectives of the redundant task (section 5);
* :mod:`scara.viz.robust`: robust control's runs, bounds, trade-off curve, video and widgets (section 6);
* :mod:`scara.viz.adaptive`: adaptive control's estimates, excitation and widgets (section 7);
* :mod:`scara.viz.robustness`: the controllers over many uncertain plants, distributions and rankings;
* :mod:`scara.viz.impedance`: impedance control's contact force, video, live figure and slider (section 8);
* :mod:`scara.viz.force`: direct and parallel force control, their live figure and slider (section 8);
* :mod:`scara.viz.drag`: drag the robot's tip, live and as a recorded video (beyond section 8);
* :mod:`scara.viz.gain_sliders`: the gain sliders of those live figures;
* :mod:`scara.viz.potentials`: the potential field, runs, energies, animation and live field (section 9);
* :mod:`scara.viz.chase`: the robot chasing a goal dragged with the mouse (section 9's last video);
* :mod:`scara.viz.widgets`: the live-figure helper (Jupyter) and precomputed sliders for the static book;
* :mod:`scara.viz.blitting`: repainting a live figure by redrawing only what changed;
* :mod:`scara.viz.animation`: animations as inline videos;
* :mod:`scara.viz.course_map`: the map of the course's chapters (front matter, "How to use this course").

Importing this package imports neither sympy nor matplotlib; each helper imports what it needs.
"""
