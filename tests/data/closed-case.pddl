; The crow takes the meat; a stick lies shut in a case; world: closed-case.yaml
; (tests/viewer_browser_test.cc).
(define (problem closed-case)
  (:domain betty)
  (:objects base stick meat)
  (:init (isBase base) (isTool stick)
         (freeToBind base) (freeToBind stick) (freeToBind meat)
         (freeToBeBound stick) (freeToBeBound meat)
         (freeToBeUnbound base) (freeToBeUnbound stick) (freeToBeUnbound meat)
         (= (total-cost) 0))
  (:goal (grabbed meat base))
  (:metric minimize (total-cost)))
