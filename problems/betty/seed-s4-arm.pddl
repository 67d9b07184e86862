; Seed Scenario 4 (Sauer 2015, Section 6), geometric form with the robot arm; world: seed-s4-arm.yaml (the robot arm).
; The target lies on the right, out of the hand's reach; of the tools in front only the longer ones
; (T3, T4) reach it.
(define (problem seed-s4-arm)
  (:domain betty)
  (:objects base t1 t2 t3 t4 target)
  (:init (isBase base) (freeToBind base) (isTool t1) (isTool t2) (isTool t3) (isTool t4)
         (freeToBind t1) (freeToBind t2) (freeToBind t3) (freeToBind t4) (freeToBind target)
         (freeToBeBound t1) (freeToBeBound t2) (freeToBeBound t3) (freeToBeBound t4) (freeToBeBound target)
         (freeToBeUnbound base) (freeToBeUnbound t1) (freeToBeUnbound t2) (freeToBeUnbound t3) (freeToBeUnbound t4) (freeToBeUnbound target)
         (= (total-cost) 0))
  (:goal (grabbed target base))
  (:metric minimize (total-cost)))
