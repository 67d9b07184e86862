; Seed Scenario 1 (Sauer 2015, Section 6), geometric form with the robot arm; world: seed-s1-arm.yaml (the robot arm).
; The target T3 is a small tool in front, out of reach; the long tool T1 reaches it; T2 is a
; short tool, also within reach. Names as in problems/betty-strips/scenario1.pddl.
(define (problem seed-s1-arm)
  (:domain betty)
  (:objects base t1 t2 t3)
  (:init (isBase base) (freeToBind base) (isTool t1) (isTool t2) (isTool t3)
         (freeToBind t1) (freeToBind t2) (freeToBind t3)
         (freeToBeBound t1) (freeToBeBound t2) (freeToBeBound t3)
         (freeToBeUnbound base) (freeToBeUnbound t1) (freeToBeUnbound t2) (freeToBeUnbound t3)
         (= (total-cost) 0))
  (:goal (grabbed t3 base))
  (:metric minimize (total-cost)))
