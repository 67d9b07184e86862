; Seed Scenario 3 (Sauer 2015, Section 6), geometric form with the robot arm; world: seed-s3-arm.yaml.
; The target lies behind the actor, another object (obj) beside it, tools T1 and T2 in front.
(define (problem seed-s3-arm)
  (:domain betty)
  (:objects base t1 t2 obj target)
  (:init (isBase base) (freeToBind base) (isTool t1) (isTool t2)
         (freeToBind t1) (freeToBind t2) (freeToBind obj) (freeToBind target)
         (freeToBeBound t1) (freeToBeBound t2) (freeToBeBound obj) (freeToBeBound target)
         (freeToBeUnbound base) (freeToBeUnbound t1) (freeToBeUnbound t2) (freeToBeUnbound obj) (freeToBeUnbound target)
         (= (total-cost) 0))
  (:goal (grabbed target base))
  (:metric minimize (total-cost)))
