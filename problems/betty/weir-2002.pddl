; After Weir, Chappell & Kacelnik 2002 (Science 297:981): food in a bucket at the bottom of a
; vertical tube, a straight wire that must be bent into a hook to lift it. World: weir-2002.yaml.
(define (problem weir-2002)
  (:domain betty)
  (:objects base wire bucket)
  (:init (isBase base) (isTool wire)
         (freeToBind base) (freeToBind wire) (freeToBind bucket)
         (freeToBeBound wire) (freeToBeBound bucket)
         (freeToBeUnbound base) (freeToBeUnbound wire) (freeToBeUnbound bucket)
         (= (total-cost) 0))
  (:goal (grabbed bucket base))
  (:metric minimize (total-cost)))
