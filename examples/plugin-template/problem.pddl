; With reach=1 the agent must step 4 times toward p5 before it can grab it: 5 steps in all.
(define (problem far-grab)
  (:domain reach)
  (:objects p0 p1 p2 p3 p4 p5 - position)
  (:init)
  (:goal (holding p5)))
