; The crow takes the stick on the table; five more lie in a rack of tubes; world: tube-rack.yaml
; (tests/render_test.cc).
(define (problem tube-rack)
  (:domain betty)
  (:objects base stick-1 stick-2 stick-3 stick-4 stick-5 stick-6)
  (:init (isBase base) (freeToBind base) (freeToBeUnbound base) (= (total-cost) 0)
         (isTool stick-1) (freeToBind stick-1) (freeToBeBound stick-1) (freeToBeUnbound stick-1)
         (isTool stick-2) (freeToBind stick-2) (freeToBeBound stick-2) (freeToBeUnbound stick-2)
         (isTool stick-3) (freeToBind stick-3) (freeToBeBound stick-3) (freeToBeUnbound stick-3)
         (isTool stick-4) (freeToBind stick-4) (freeToBeBound stick-4) (freeToBeUnbound stick-4)
         (isTool stick-5) (freeToBind stick-5) (freeToBeBound stick-5) (freeToBeUnbound stick-5)
         (isTool stick-6) (freeToBind stick-6) (freeToBeBound stick-6) (freeToBeUnbound stick-6))
  (:goal (grabbed stick-1 base))
  (:metric minimize (total-cost)))
