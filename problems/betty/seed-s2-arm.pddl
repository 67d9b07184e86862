; Seed Scenario 2 (Sauer 2015, Section 6), geometric form with the robot arm; world: seed-s2-arm.yaml (the robot arm).
; The target is a ball in front, out of the hand's reach, within reach of the long tool T1.
(define (problem seed-s2-arm)
  (:domain betty)
  (:objects base t1 ball)
  (:init (isBase base) (freeToBind base) (isTool t1)
         (freeToBind t1) (freeToBind ball)
         (freeToBeBound t1) (freeToBeBound ball)
         (freeToBeUnbound base) (freeToBeUnbound t1) (freeToBeUnbound ball)
         (= (total-cost) 0))
  (:goal (grabbed ball base))
  (:metric minimize (total-cost)))
